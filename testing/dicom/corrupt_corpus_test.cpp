// SPDX-License-Identifier: Apache-2.0 — testing/dicom/corrupt_corpus_test.cpp: the corrupt-data
// corpus of issue 14 point 2 (docs/reliability.md). From every series of ../shared/dicom it
// generates broken cases under the build tree — truncations (header, pixel data, inside an
// encapsulated fragment), seeded byte flips, huge and odd element lengths, pixel data shorter and
// longer than Rows × Columns × frames, BitsAllocated 1/12/32/64, zero/negative/NaN spacing and
// thickness, zero and non-orthonormal orientation, duplicated and contradictory positions, absurd
// dimensions — plus a folder of 10,000 tiny files, and runs the real planecast-scan and
// planecast-import on each one in a child process limited to 2 GB of address space and a time
// bound. Each run must end by exit (no signal), in time, with a documented exit code other than
// 70 (Internal), and a failing run must print one line naming the case's file or folder.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

constexpr rlim_t kAddressSpace = rlim_t{2} << 30;  // 2 GB per child
constexpr double kCaseSeconds = 30.0;              // per app run (the machine may be loaded)

std::string cat(std::initializer_list<std::string> parts) {
    std::string s;
    for (const auto& p : parts) s.append(p);
    return s;
}

Bytes read_bytes(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(f), {});
}
void write_bytes(const fs::path& p, const Bytes& b) {
    std::ofstream f(p, std::ios::binary);
    f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}
std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

struct RunOutcome {
    int exit_code = -1;  ///< -1: killed by a signal
    int signal = 0;
    bool timed_out = false;
    double seconds = 0;
    long max_rss_kb = 0;
    std::string out, err;
};

// fork + exec with RLIMIT_AS and a wall-clock bound (SIGKILL on expiry); stdout/stderr to files.
RunOutcome run_bounded(const std::vector<std::string>& argv, const fs::path& log_stem) {
    const fs::path out_file = log_stem.string() + ".out", err_file = log_stem.string() + ".err";
    RunOutcome r;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<char*> args;  // built before fork: the child only calls async-signal-safe code
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        const rlimit as{kAddressSpace, kAddressSpace};
        ::setrlimit(RLIMIT_AS, &as);
        const rlimit core{0, 0};
        ::setrlimit(RLIMIT_CORE, &core);
        const int o = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(o, 1);
        ::dup2(e, 2);
        ::execv(args[0], args.data());
        ::_exit(127);
    }
    int status = 0;
    rusage ru{};
    for (;;) {
        const pid_t w = ::wait4(pid, &status, WNOHANG, &ru);
        if (w == pid) break;
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (r.seconds > kCaseSeconds && !r.timed_out) {
            r.timed_out = true;
            ::kill(pid, SIGKILL);
        }
        ::usleep(2000);
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.max_rss_kb = ru.ru_maxrss;
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = slurp(out_file);
    r.err = slurp(err_file);
    return r;
}

// ---- locating elements in the raw bytes (little endian, explicit or implicit VR) ----

bool long_vr(std::uint8_t a, std::uint8_t b) {
    static const char* kLong[] = {"OB", "OW", "OF", "OD", "OL", "OV", "SQ",
                                  "UN", "UT", "UC", "UR", "SV", "UV"};
    for (const char* v : kLong)
        if (a == v[0] && b == v[1]) return true;
    return false;
}
bool is_vr(std::uint8_t a, std::uint8_t b) { return a >= 'A' && a <= 'Z' && b >= 'A' && b <= 'Z'; }

struct Element {
    std::size_t tag_at = 0;     ///< offset of the tag
    std::size_t length_at = 0;  ///< offset of the length field
    int length_bytes = 0;       ///< 2 or 4
    std::size_t value_at = 0;
};

// The last occurrence of (group,element) written little endian whose next bytes look like an
// element header; the last one, so that PixelData inside an icon sequence is not picked.
std::optional<Element> find_element(const Bytes& b, std::uint16_t group, std::uint16_t elem) {
    const std::uint8_t t[4] = {
        static_cast<std::uint8_t>(group & 0xff), static_cast<std::uint8_t>(group >> 8),
        static_cast<std::uint8_t>(elem & 0xff), static_cast<std::uint8_t>(elem >> 8)};
    std::optional<Element> found;
    for (std::size_t i = 132; i + 8 <= b.size(); ++i) {
        if (std::memcmp(&b[i], t, 4) != 0) continue;
        Element e;
        e.tag_at = i;
        if (is_vr(b[i + 4], b[i + 5])) {
            if (long_vr(b[i + 4], b[i + 5])) {
                if (i + 12 > b.size()) continue;
                e.length_at = i + 8, e.length_bytes = 4, e.value_at = i + 12;
            } else {
                e.length_at = i + 6, e.length_bytes = 2, e.value_at = i + 8;
            }
        } else {
            e.length_at = i + 4, e.length_bytes = 4, e.value_at = i + 8;
        }
        found = e;
        if (group != 0x7fe0) return found;  // header tags: the first one is the real one
    }
    return found;
}

void put_length(Bytes& b, const Element& e, std::uint32_t v) {
    for (int k = 0; k < e.length_bytes; ++k)
        b[e.length_at + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v >> (8 * k));
}

// ---- the corpus ----

struct Case {
    std::string name;
    fs::path dir;             ///< what the apps are given
    fs::path victim;          ///< the corrupted file (empty for folder-level cases)
    bool unreadable = false;  ///< the victim holds no image: a success must name it
};

struct Totals {
    int cases = 0, runs = 0, crashes = 0, hangs = 0, internal = 0, undocumented = 0, unnamed = 0,
        out_of_memory = 0, known_open = 0;
    long max_rss_kb = 0;
    double max_seconds = 0;
    std::vector<std::string> findings;
};

class Corpus {
public:
    explicit Corpus(fs::path root) : root_(std::move(root)) {
        fs::remove_all(root_);
        fs::create_directories(root_);
    }

    // A case folder: the victim (written from `bytes`) plus `companions` linked unchanged.
    void add_bytes(const std::string& name, const fs::path& source, const Bytes& bytes,
                   const std::vector<fs::path>& companions, bool unreadable = false) {
        const fs::path dir = root_ / name;
        fs::create_directories(dir);
        const fs::path victim = dir / source.filename();
        write_bytes(victim, bytes);
        for (const auto& c : companions) fs::create_symlink(c, dir / c.filename());
        cases_.push_back({name, dir, victim, unreadable});
    }

    // A case whose victim is the source re-saved by DCMTK after `edit` (same transfer syntax).
    bool add_edit(const std::string& name, const fs::path& source,
                  const std::function<void(DcmDataset&)>& edit,
                  const std::vector<fs::path>& companions) {
        DcmFileFormat ff;
        if (ff.loadFile(source.c_str()).bad()) return false;
        DcmDataset& ds = *ff.getDataset();
        const E_TransferSyntax xfer = ds.getOriginalXfer();
        edit(ds);
        const fs::path dir = root_ / name;
        fs::create_directories(dir);
        const fs::path victim = dir / source.filename();
        if (ff.saveFile(victim.c_str(), xfer).bad()) {
            fs::remove_all(dir);
            return false;
        }
        for (const auto& c : companions) fs::create_symlink(c, dir / c.filename());
        cases_.push_back({name, dir, victim});
        return true;
    }

    // A folder-level case: files written by `fill`.
    void add_folder(const std::string& name, const std::function<void(const fs::path&)>& fill) {
        const fs::path dir = root_ / name;
        fs::create_directories(dir);
        fill(dir);
        cases_.push_back({name, dir, {}});
    }

    const std::vector<Case>& cases() const { return cases_; }
    const fs::path& root() const { return root_; }

private:
    fs::path root_;
    std::vector<Case> cases_;
};

std::vector<fs::path> dicom_files(const fs::path& dir) {
    std::vector<fs::path> v;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file()) v.push_back(e.path());
    std::sort(v.begin(), v.end());
    return v;
}

void add_byte_cases(Corpus& c, const std::string& tag, const fs::path& src,
                    const std::vector<fs::path>& comp, std::mt19937& rng, bool full) {
    const Bytes orig = read_bytes(src);
    const auto pixel = find_element(orig, 0x7fe0, 0x0010);
    const std::size_t pix = pixel ? pixel->value_at : orig.size() / 2;
    // Truncation: in the preamble, the meta header, the dataset, just before and inside the
    // pixel data, one byte short of the end.
    std::set<std::size_t> cuts = {0,
                                  131,
                                  200,
                                  pix > 8 ? pix - 8 : 0,
                                  pix + 1,
                                  pix + (orig.size() - pix) / 2,
                                  orig.size() - 1};
    if (!full) cuts = {pix + (orig.size() - pix) / 2, orig.size() - 1};
    // Inside an encapsulated fragment: the middle of the second fragment item (FFFE,E000).
    if (pixel && pixel->length_bytes == 4 &&
        (orig[pixel->length_at] == 0xff && orig[pixel->length_at + 3] == 0xff)) {
        int item = 0;
        for (std::size_t i = pix; i + 8 <= orig.size(); ++i) {
            if (orig[i] == 0xfe && orig[i + 1] == 0xff && orig[i + 2] == 0x00 &&
                orig[i + 3] == 0xe0 && ++item == 2) {
                std::uint32_t len = 0;
                std::memcpy(&len, &orig[i + 4], 4);
                cuts.insert(std::min(orig.size() - 1, i + 8 + len / 2));
                cuts.insert(std::min(orig.size() - 1, i + 4));
                break;
            }
        }
    }
    for (std::size_t cut : cuts) {
        if (cut >= orig.size()) continue;
        // Cut before the pixel data the file holds no image: an import that succeeds without it
        // must name it.
        const bool in_pixel_header = pixel && cut + 8 == pix;
        c.add_bytes(in_pixel_header ? cat({tag, "_trunc_in_pixel_element_header"})
                                    : cat({tag, "_trunc_", std::to_string(cut)}),
                    src, Bytes(orig.begin(), orig.begin() + static_cast<std::ptrdiff_t>(cut)), comp,
                    cut < pix);
    }
    // Seeded random byte flips: in the first 4 KB (the header) and anywhere.
    const int flips = full ? 4 : 2;
    for (int k = 0; k < flips; ++k) {
        Bytes b = orig;
        const std::size_t span = (k % 2 == 0) ? std::min<std::size_t>(4096, b.size()) : b.size();
        std::uniform_int_distribution<std::size_t> at(0, span - 1);
        for (int f = 0; f < 24; ++f) b[at(rng)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        c.add_bytes(cat({tag, "_flip_", std::to_string(k)}), src, b, comp);
    }
    if (!full) return;
    // Element lengths set to huge and to odd values.
    struct Target {
        std::uint16_t g, e;
        const char* name;
    };
    for (const Target t : {Target{0x0028, 0x0010, "rows"}, Target{0x0020, 0x0032, "ipp"},
                           Target{0x0028, 0x0030, "spacing"}, Target{0x7fe0, 0x0010, "pixel"},
                           Target{0x0008, 0x0060, "modality"}}) {
        const auto el = find_element(orig, t.g, t.e);
        if (!el) continue;
        std::uint32_t current = 0;
        for (int k = 0; k < el->length_bytes; ++k)
            current |= std::uint32_t{orig[el->length_at + static_cast<std::size_t>(k)]} << (8 * k);
        const std::uint32_t huge = el->length_bytes == 2 ? 0xfffeu : 0xfffffff0u;
        for (const auto& [label, v] :
             {std::pair<const char*, std::uint32_t>{"huge", huge}, {"odd", current | 1u}}) {
            if (current == 0xffffffffu && std::string(label) != "huge") continue;
            Bytes b = orig;
            put_length(b, *el, v);
            c.add_bytes(cat({tag, "_len_", t.name, "_", label}), src, b, comp);
        }
    }
    // Pixel data shorter or longer than Rows × Columns × frames (native only).
    if (pixel && pixel->length_bytes == 4 && orig[pixel->length_at + 3] != 0xff) {
        const std::size_t n = orig.size() - pix;
        Bytes shorter(orig.begin(), orig.begin() + static_cast<std::ptrdiff_t>(pix + n / 2));
        put_length(shorter, *pixel, static_cast<std::uint32_t>(n / 2));
        c.add_bytes(cat({tag, "_pixels_short"}), src, shorter, comp);
        Bytes longer = orig;
        longer.resize(orig.size() + 4096, 0x5a);
        put_length(longer, *pixel, static_cast<std::uint32_t>(n + 4096));
        c.add_bytes(cat({tag, "_pixels_long"}), src, longer, comp);
    }
}

void add_edit_cases(Corpus& c, const std::string& tag, const fs::path& src,
                    const std::vector<fs::path>& comp) {
    using Edit = std::function<void(DcmDataset&)>;
    auto u16 = [](const DcmTagKey& k, Uint16 v) -> Edit {
        return [k, v](DcmDataset& d) { d.putAndInsertUint16(k, v); };
    };
    auto str = [](const DcmTagKey& k, std::string v) -> Edit {
        return [k, v](DcmDataset& d) { d.putAndInsertString(k, v.c_str()); };
    };
    const std::vector<std::pair<std::string, Edit>> edits = {
        {"bits1", u16(DCM_BitsAllocated, 1)},
        {"bits12", u16(DCM_BitsAllocated, 12)},
        {"bits32", u16(DCM_BitsAllocated, 32)},
        {"bits64", u16(DCM_BitsAllocated, 64)},
        {"bitsstored0", u16(DCM_BitsStored, 0)},
        {"highbit40", u16(DCM_HighBit, 40)},
        {"samples0", u16(DCM_SamplesPerPixel, 0)},
        {"rows0", u16(DCM_Rows, 0)},
        {"rows_huge",
         [](DcmDataset& d) {
             d.putAndInsertUint16(DCM_Rows, 65535);
             d.putAndInsertUint16(DCM_Columns, 65535);
         }},
        {"frames_huge", str(DCM_NumberOfFrames, "2147483647")},
        {"frames_many",
         [](DcmDataset& d) {
             d.putAndInsertUint16(DCM_Rows, 40000);
             d.putAndInsertUint16(DCM_Columns, 40000);
             d.putAndInsertString(DCM_NumberOfFrames, "1");
         }},
        {"spacing0", str(DCM_PixelSpacing, "0\\0")},
        {"spacing_neg", str(DCM_PixelSpacing, "-0.5\\-0.5")},
        {"spacing_nan", str(DCM_PixelSpacing, "NaN\\NaN")},
        {"thickness0", str(DCM_SliceThickness, "0")},
        {"thickness_neg", str(DCM_SliceThickness, "-2.5")},
        {"thickness_nan", str(DCM_SliceThickness, "NaN")},
        {"iop_zero", str(DCM_ImageOrientationPatient, "0\\0\\0\\0\\0\\0")},
        {"iop_parallel", str(DCM_ImageOrientationPatient, "1\\0\\0\\1\\0\\0")},
        {"iop_skew", str(DCM_ImageOrientationPatient, "1\\0\\0\\0.7\\0.7\\0")},
        {"iop_long", str(DCM_ImageOrientationPatient, "3\\0\\0\\0\\5\\0")},
        {"iop_nan", str(DCM_ImageOrientationPatient, "NaN\\0\\0\\0\\1\\0")},
        {"ipp_nan", str(DCM_ImagePositionPatient, "NaN\\0\\0")},
        {"ipp_off_axis", str(DCM_ImagePositionPatient, "37\\-41\\0")},
        {"slope0", str(DCM_RescaleSlope, "0")},
        {"slope_nan", str(DCM_RescaleSlope, "NaN")},
        {"mosaic_tiles_huge",
         [](DcmDataset& d) {
             d.putAndInsertString(DCM_ImageType, "ORIGINAL\\PRIMARY\\M\\ND\\MOSAIC");
             d.putAndInsertString(DcmTagKey(0x0019, 0x100a), "999999");
         }},
        {"no_pixels", [](DcmDataset& d) { delete d.remove(DCM_PixelData); }},
    };
    for (const auto& [label, e] : edits) c.add_edit(cat({tag, "_", label}), src, e, comp);
    // Duplicated positions: the victim's IPP copied onto a companion; contradictory: the same
    // position but another orientation / pixel spacing / size.
    if (comp.empty()) return;
    OFString ipp;
    {
        DcmFileFormat ff;
        if (ff.loadFile(src.c_str()).bad() ||
            ff.getDataset()->findAndGetOFStringArray(DCM_ImagePositionPatient, ipp).bad())
            return;
    }
    const std::vector<fs::path> rest(comp.begin() + 1, comp.end());
    auto with_src = [&](std::vector<fs::path> v) {
        v.push_back(src);
        return v;
    };
    c.add_edit(
        cat({tag, "_dup_position"}), comp[0],
        [ipp](DcmDataset& d) { d.putAndInsertString(DCM_ImagePositionPatient, ipp.c_str()); },
        with_src(rest));
    c.add_edit(
        cat({tag, "_dup_position_other_iop"}), comp[0],
        [ipp](DcmDataset& d) {
            d.putAndInsertString(DCM_ImagePositionPatient, ipp.c_str());
            d.putAndInsertString(DCM_ImageOrientationPatient, "0\\1\\0\\0\\0\\-1");
        },
        with_src(rest));
    c.add_edit(
        cat({tag, "_dup_position_other_spacing"}), comp[0],
        [ipp](DcmDataset& d) {
            d.putAndInsertString(DCM_ImagePositionPatient, ipp.c_str());
            d.putAndInsertString(DCM_PixelSpacing, "7\\7");
        },
        with_src(rest));
    c.add_edit(
        cat({tag, "_dup_sop_uid"}), comp[0],
        [src](DcmDataset& d) {
            DcmFileFormat ff;
            OFString uid;
            if (ff.loadFile(src.c_str()).good() &&
                ff.getDataset()->findAndGetOFString(DCM_SOPInstanceUID, uid).good())
                d.putAndInsertString(DCM_SOPInstanceUID, uid.c_str());
        },
        with_src(rest));
}

void add_tiny_files(const fs::path& dir) {
    std::mt19937 rng(14);
    for (int i = 0; i < 10000; ++i) {
        Bytes b;
        switch (i % 5) {
            case 0:
                break;  // empty
            case 1:
                b.assign(1 + rng() % 64, 0);
                break;
            case 2:  // a preamble and "DICM", then nothing or a few random bytes
                b.assign(128, 0);
                b.insert(b.end(), {'D', 'I', 'C', 'M'});
                for (unsigned k = rng() % 40; k > 0; --k)
                    b.push_back(static_cast<std::uint8_t>(rng()));
                break;
            case 3:  // a meta-header group length, then garbage
                b.assign(128, 0);
                b.insert(b.end(),
                         {'D', 'I', 'C', 'M', 2, 0, 0, 0, 'U', 'L', 4, 0, 0xff, 0xff, 0xff, 0x7f});
                for (unsigned k = rng() % 60; k > 0; --k)
                    b.push_back(static_cast<std::uint8_t>(rng()));
                break;
            default:  // random
                for (unsigned k = 1 + rng() % 200; k > 0; --k)
                    b.push_back(static_cast<std::uint8_t>(rng()));
        }
        char name[32];
        std::snprintf(name, sizeof name, "f%05d.dcm", i);
        write_bytes(dir / name, b);
    }
}

// Checks one run; returns a finding ("" when the run is acceptable).
// Findings not fixed yet (docs/reliability.md, "open findings"): counted and printed, not failed.
std::string known_open([[maybe_unused]] const Case& c,
                       [[maybe_unused]] const std::string& finding) {
    // None at present: a file cut inside the PixelData element header is now a bad slice of its
    // series (CorruptCorpusFindings.ImportRefusesASliceCutInsideItsPixelDataHeaderNamingIt).
    return {};
}

std::string judge(const std::string& app, const Case& c, const RunOutcome& r) {
    if (r.timed_out) return "hang";
    if (r.signal != 0) return cat({"crash (signal ", std::to_string(r.signal), ")"});
    if (r.exit_code == 70) return cat({"internal error: ", r.err});
    static const std::set<int> kDocumented = {0, 3, 4, 5, 7, 8};
    if (!kDocumented.count(r.exit_code))
        return cat({"undocumented exit ", std::to_string(r.exit_code), ": ", r.err});
    if (r.err.find("out of memory") != std::string::npos) return cat({"out of memory: ", r.err});
    if (r.exit_code != 0) {
        // One line (the last of stderr; warnings may come first), "planecast-APP: " + the file.
        std::string e = r.err;
        while (!e.empty() && e.back() == '\n') e.pop_back();
        const std::string last =
            e.substr(e.rfind('\n') == std::string::npos ? 0 : e.rfind('\n') + 1);
        if (last.rfind(app + ": ", 0) != 0) return cat({"error line without the app name: ", e});
        if (last.find(c.dir.string()) == std::string::npos &&
            (c.victim.empty() || last.find(c.victim.filename().string()) == std::string::npos))
            return cat({"error line names neither the file nor the folder: ", last});
    } else if (app == "planecast-import" && c.unreadable &&
               r.err.find(c.victim.filename().string()) == std::string::npos) {
        return "success without naming the unreadable file it skipped";
    }
    return {};
}

// Counts one run's finding under its kind and keeps it for the failure message.
void tally(Totals& t, const RunOutcome& r, const std::string& finding, const std::string& where) {
    if (r.timed_out)
        ++t.hangs;
    else if (r.signal)
        ++t.crashes;
    else if (r.exit_code == 70)
        ++t.internal;
    else if (finding.rfind("out of memory", 0) == 0)
        ++t.out_of_memory;
    else if (finding.rfind("undocumented", 0) == 0)
        ++t.undocumented;
    else
        ++t.unnamed;
    t.findings.push_back(cat({where, ": ", finding}));
}

TEST(CorruptCorpus, EveryCaseEndsWithADocumentedOutcome) {
    const fs::path shared = fs::path(PLANECAST_SHARED_DIR) / "dicom";
    if (!fs::is_directory(shared)) GTEST_SKIP() << "no shared data at " << shared;
    const auto t0 = std::chrono::steady_clock::now();
    Corpus corpus(fs::path(PLANECAST_BINARY_DIR) / "corrupt-corpus");
    std::mt19937 rng(20261216);
    int series_dirs = 0;
    for (const auto& entry : fs::directory_iterator(shared)) {
        if (!entry.is_directory()) continue;
        ++series_dirs;
        const auto files = dicom_files(entry.path());
        const std::string tag = entry.path().filename().string();
        // The victim is the middle file; two neighbours keep a stack around it.
        const std::size_t mid = files.size() / 2;
        std::vector<fs::path> comp;
        for (std::size_t k : {mid + 1, mid + 2})
            if (k < files.size()) comp.push_back(files[k]);
        if (comp.size() < 2 && mid >= 1) comp.push_back(files[mid - 1]);
        add_byte_cases(corpus, tag, files[mid], comp, rng, true);
        add_edit_cases(corpus, tag, files[mid], comp);
        // Every other file of a transfer-syntax zoo: truncation and flips reach every codec.
        if (tag.find("zoo") != std::string::npos)
            for (std::size_t k = 0; k < files.size(); ++k)
                if (k != mid)
                    add_byte_cases(corpus, cat({tag, "_", files[k].filename().string()}), files[k],
                                   {}, rng, false);
    }
    ASSERT_GE(series_dirs, 1);
    corpus.add_folder("tiny_files_10000", add_tiny_files);
    const double generated =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    const fs::path logs = corpus.root() / "_logs";
    fs::create_directories(logs);
    const std::string bin = fs::path(PLANECAST_BINARY_DIR) / "bin";
    // Which cases run: every one with PLANECAST_CORPUS_STRIDE=1 (the documented full run,
    // docs/reliability.md); by default every 3rd generated case plus every folder case, so that
    // CI (scripts/test.sh) stays within its time (each kind of corruption is generated for every
    // series in turn, so a stride still reaches every kind and every series)
    std::size_t stride = 3;
    if (const char* e = std::getenv("PLANECAST_CORPUS_STRIDE"))
        stride = std::max<std::size_t>(1, std::strtoul(e, nullptr, 10));
    std::vector<std::size_t> chosen;
    for (std::size_t k = 0; k < corpus.cases().size(); ++k)
        if (k % stride == 0 || corpus.cases()[k].name.rfind("tiny_files", 0) == 0)
            chosen.push_back(k);
    std::printf("corrupt corpus: running %zu of %zu generated cases (stride %zu)\n", chosen.size(),
                corpus.cases().size(), stride);
    Totals t;
    std::mutex m;
    std::atomic<std::size_t> next{0};
    // Two cases at a time (each app run is mostly process start-up and file I/O).
    auto worker = [&](int w) {
        const fs::path out = corpus.root() / cat({"_out", std::to_string(w)});
        for (std::size_t i; (i = next++) < chosen.size();) {
            const Case& c = corpus.cases()[chosen[i]];
            fs::remove_all(out);
            fs::create_directories(out);
            // --series 0: a corruption that splits the series must not stop at "choose one"
            const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
                {"planecast-scan", {bin + "/planecast-scan", c.dir.string(), "--json"}},
                {"planecast-import",
                 {bin + "/planecast-import", c.dir.string(), "--series", "0", "--out",
                  (out / "v.nrrd").string(), "--threads", "2"}},
            };
            for (const auto& [app, argv] : runs) {
                const RunOutcome r = run_bounded(argv, logs / cat({c.name, ".", app}));
                const std::string finding = judge(app, c, r);
                const std::lock_guard<std::mutex> lock(m);
                ++t.runs;
                t.max_rss_kb = std::max(t.max_rss_kb, r.max_rss_kb);
                t.max_seconds = std::max(t.max_seconds, r.seconds);
                if (finding.empty()) continue;
                if (const std::string why = known_open(c, finding); !why.empty()) {
                    ++t.known_open;
                    std::printf("known open: %s %s: %s (%s)\n", c.name.c_str(), app.c_str(),
                                finding.c_str(), why.c_str());
                    continue;
                }
                tally(t, r, finding, cat({c.name, " ", app}));
            }
            const std::lock_guard<std::mutex> lock(m);
            ++t.cases;
        }
        fs::remove_all(out);
    };
    std::thread second(worker, 1);
    worker(0);
    second.join();
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& f : t.findings) ADD_FAILURE() << f;
    std::printf(
        "corrupt corpus: %d cases from %d series folders, %d app runs (planecast-scan, "
        "planecast-import), %d crashes, %d hangs, %d internal errors, %d out-of-memory, %d "
        "undocumented exits, %d unnamed errors, %d known open; max %.1f s and %ld MB RSS per run "
        "(limit 2 GB address space, %.0f s); %.0f s total (%.0f s generating)\n",
        t.cases, series_dirs, t.runs, t.crashes, t.hangs, t.internal, t.out_of_memory,
        t.undocumented, t.unnamed, t.known_open, t.max_seconds, t.max_rss_kb / 1024, kCaseSeconds,
        total, generated);
    // The cases stay under the build tree for inspection only when something failed.
    if (t.findings.empty()) fs::remove_all(corpus.root());
}

// ---- volume files: the NRRD / NIfTI / MHA header readers (ITK's, behind volume::read_volume) ----

// Replaces the header line starting with `key` (text headers: NRRD, MHA) by `line`.
Bytes replace_line(const Bytes& b, const std::string& key, const std::string& line) {
    std::string text(b.begin(), b.end());
    const std::size_t at = text.find("\n" + key);
    if (at == std::string::npos) return {};
    const std::size_t end = text.find('\n', at + 1);
    text.replace(at + 1, end - at - 1, line);
    return Bytes(text.begin(), text.end());
}

template <class T>
Bytes poke(Bytes b, std::size_t offset, T value) {
    std::memcpy(&b[offset], &value, sizeof value);
    return b;
}

void add_volume_cases(Corpus& c, const fs::path& src, std::mt19937& rng) {
    const Bytes orig = read_bytes(src);
    const std::string ext = src.extension().string();
    const std::string tag = "volume" + ext;
    std::size_t header = 348;
    if (ext != ".nii") {
        const std::string text(orig.begin(), orig.end());
        header = ext == ".nrrd" ? text.find("\n\n") + 2 : text.find("ElementDataFile");
        header = text.find('\n', header - 1) + 1;
    }
    for (std::size_t cut : {std::size_t{0}, std::size_t{7}, header / 2, header - 1, header + 1,
                            header + (orig.size() - header) / 2, orig.size() - 1})
        c.add_bytes(cat({tag, "_trunc_", std::to_string(cut)}), src,
                    Bytes(orig.begin(), orig.begin() + static_cast<std::ptrdiff_t>(cut)), {});
    for (int k = 0; k < 4; ++k) {
        Bytes b = orig;
        std::uniform_int_distribution<std::size_t> at(0, header - 1);
        for (int f = 0; f < 6; ++f) b[at(rng)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        c.add_bytes(cat({tag, "_flip_", std::to_string(k)}), src, b, {});
    }
    std::vector<std::pair<std::string, Bytes>> edits;
    if (ext == ".nrrd") {
        for (const auto& [name, key, line] : std::vector<std::array<std::string, 3>>{
                 {"sizes_huge", "sizes:", "sizes: 100000 100000 100000"},
                 {"sizes_zero", "sizes:", "sizes: 0 512 3"},
                 {"sizes_negative", "sizes:", "sizes: -5 512 3"},
                 {"sizes_two", "sizes:", "sizes: 512 512"},
                 {"dimension_9", "dimension:", "dimension: 9"},
                 {"type_double", "type:", "type: double"},
                 {"type_unknown", "type:", "type: quaternion"},
                 {"encoding_gzip", "encoding:", "encoding: gzip"},
                 {"encoding_unknown", "encoding:", "encoding: rot13"},
                 {"directions_nan",
                  "space directions:", "space directions: (nan,0,0) (0,1,0) (0,0,1)"},
                 {"directions_zero",
                  "space directions:", "space directions: (0,0,0) (0,0,0) (0,0,0)"},
                 {"directions_parallel",
                  "space directions:", "space directions: (1,0,0) (1,0,0) (0,0,1)"},
                 {"space_unknown", "space:", "space: left-up-sideways"},
             })
            edits.push_back({name, replace_line(orig, key, line)});
    } else if (ext == ".mha") {
        for (const auto& [name, key, line] : std::vector<std::array<std::string, 3>>{
                 {"dimsize_huge", "DimSize", "DimSize = 100000 100000 100000"},
                 {"dimsize_zero", "DimSize", "DimSize = 0 0 0"},
                 {"dimsize_negative", "DimSize", "DimSize = -512 512 3"},
                 {"ndims_9", "NDims", "NDims = 9"},
                 {"type_double", "ElementType", "ElementType = MET_DOUBLE"},
                 {"type_unknown", "ElementType", "ElementType = MET_WHATEVER"},
                 {"spacing_zero", "ElementSpacing", "ElementSpacing = 0 0 0"},
                 {"spacing_nan", "ElementSpacing", "ElementSpacing = nan nan nan"},
                 {"matrix_zero", "TransformMatrix", "TransformMatrix = 0 0 0 0 0 0 0 0 0"},
                 {"datafile_missing", "ElementDataFile", "ElementDataFile = missing.raw"},
                 {"compressed", "CompressedData", "CompressedData = True"},
             })
            edits.push_back({name, replace_line(orig, key, line)});
    } else {  // NIfTI-1: dim int16[8] at 40, datatype int16 at 70, bitpix at 72, pixdim at 76,
              // vox_offset float at 108, sizeof_hdr int32 at 0, magic at 344
        edits = {
            {"dim_huge", poke(poke(poke(orig, 42, std::int16_t{32767}), 44, std::int16_t{32767}),
                              46, std::int16_t{32767})},
            {"dim_zero", poke(orig, 42, std::int16_t{0})},
            {"dim_negative", poke(orig, 44, std::int16_t{-3})},
            {"ndim_0", poke(orig, 40, std::int16_t{0})},
            {"ndim_9", poke(orig, 40, std::int16_t{9})},
            {"datatype_double", poke(poke(orig, 70, std::int16_t{64}), 72, std::int16_t{64})},
            {"datatype_rgb", poke(poke(orig, 70, std::int16_t{128}), 72, std::int16_t{24})},
            {"datatype_unknown", poke(orig, 70, std::int16_t{9999})},
            {"pixdim_zero", poke(poke(orig, 80, 0.0f), 84, 0.0f)},
            {"pixdim_nan", poke(orig, 80, std::numeric_limits<float>::quiet_NaN())},
            {"pixdim_negative", poke(orig, 88, -2.5f)},
            {"vox_offset_huge", poke(orig, 108, 1e9f)},
            {"vox_offset_negative", poke(orig, 108, -352.0f)},
            {"sizeof_hdr_0", poke(orig, 0, std::int32_t{0})},
            {"magic_broken", poke(orig, 344, std::int32_t{0x41414141})},
            {"sform_nan",
             poke(poke(orig, 254, std::int16_t{1}), 280, std::numeric_limits<float>::quiet_NaN())},
        };
    }
    for (const auto& [name, b] : edits)
        if (!b.empty()) c.add_bytes(cat({tag, "_", name}), src, b, {});
}

TEST(CorruptCorpus, VolumeFilesEndWithADocumentedOutcome) {
    const fs::path series =
        fs::path(PLANECAST_SHARED_DIR) / "dicom" / "ct_tcia_pancreas_reversed_missing_slice";
    if (!fs::is_directory(series)) GTEST_SKIP() << "no shared series at " << series;
    const auto t0 = std::chrono::steady_clock::now();
    const std::string bin = fs::path(PLANECAST_BINARY_DIR) / "bin";
    Corpus corpus(fs::path(PLANECAST_BINARY_DIR) / "corrupt-volumes");
    // The source volumes: three slices of a real CT, imported into each format.
    const fs::path src_dir = corpus.root() / "_source";
    fs::create_directories(src_dir / "dicom");
    const auto files = dicom_files(series);
    ASSERT_GE(files.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k)
        fs::create_symlink(files[k], src_dir / "dicom" / files[k].filename());
    std::mt19937 rng(14);
    for (const char* ext : {".nrrd", ".nii", ".mha"}) {
        const fs::path v = src_dir / cat({"v", ext});
        const RunOutcome r = run_bounded({bin + "/planecast-import", (src_dir / "dicom").string(),
                                          "--out", v.string(), "--threads", "2"},
                                         src_dir / cat({"import", ext}));
        ASSERT_EQ(r.exit_code, 0) << r.err;
        add_volume_cases(corpus, v, rng);
    }
    const fs::path logs = corpus.root() / "_logs";
    fs::create_directories(logs);
    Totals t;
    for (const Case& c : corpus.cases()) {
        const fs::path out = corpus.root() / "_out";
        fs::remove_all(out);
        fs::create_directories(out);
        const RunOutcome r = run_bounded({bin + "/planecast-resample", c.victim.string(), "--out",
                                          (out / "r.nrrd").string(), "--threads", "2"},
                                         logs / c.name);
        ++t.cases, ++t.runs;
        t.max_rss_kb = std::max(t.max_rss_kb, r.max_rss_kb);
        t.max_seconds = std::max(t.max_seconds, r.seconds);
        const std::string finding = judge("planecast-resample", c, r);
        if (finding.empty()) continue;
        tally(t, r, finding, c.name);
    }
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& f : t.findings) ADD_FAILURE() << f;
    std::printf(
        "corrupt volume files: %d cases (NRRD, NIfTI, MHA), %d planecast-resample runs, %d "
        "crashes, %d hangs, %d internal errors, %d out-of-memory, %d undocumented exits, "
        "%d unnamed errors; max %.1f s and %ld MB RSS per run; %.0f s total\n",
        t.cases, t.runs, t.crashes, t.hangs, t.internal, t.out_of_memory, t.undocumented, t.unnamed,
        t.max_seconds, t.max_rss_kb / 1024, total);
    if (t.findings.empty()) fs::remove_all(corpus.root());
}

}  // namespace
