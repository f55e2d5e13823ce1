// SPDX-License-Identifier: Apache-2.0 — libs/imageio/src/codec.cpp: loads the OpenImageIO codec
// module on the first image read or write (codec.hpp says why).
#include "codec.hpp"

#include <string>
#include <vector>

#include <dlfcn.h>

#if PLANECAST_IMAGEIO_LINKED
extern "C" const planecast::imageio::detail::Codec* planecast_imageio_codec();
namespace planecast::imageio::detail {
const Codec& codec(const std::string&) { return *planecast_imageio_codec(); }
#else
namespace planecast::imageio::detail {
namespace {

struct Loaded {
    const Codec* codec = nullptr;
    std::string error;  // why it is not loaded
};

/// Where the module may be, in order: beside the object this code is linked into (an installed
/// Python module), the build tree's lib folder (the run path every binary also carries), then
/// the bare name for the loader's own search. Absolute paths first because a dlopen under
/// AddressSanitizer is made from libasan, whose run path is not the caller's.
std::vector<std::string> candidates() {
    std::vector<std::string> out;
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&candidates), &info) && info.dli_fname &&
        info.dli_fname[0] == '/') {
        std::string self = info.dli_fname;
        out.push_back(self.substr(0, self.rfind('/') + 1) + kCodecModule);
    }
    out.push_back(std::string(PLANECAST_IMAGEIO_MODULE_DIR) + "/" + kCodecModule);
    out.push_back(kCodecModule);
    return out;
}

Loaded load() {
    Loaded l;
    // RTLD_LOCAL: OpenImageIO's symbols stay out of the global namespace; never dlclose'd
    // (OpenImageIO keeps static caches and threads until exit)
    void* handle = nullptr;
    for (const std::string& path : candidates()) {
        handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (handle) break;
        const char* why = dlerror();
        l.error +=
            (l.error.empty() ? "" : "; ") + std::string(why ? why : path + ": dlopen failed");
    }
    if (!handle) return l;
    l.error.clear();
    using Entry = const Codec* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, kCodecSymbol));
    if (!entry) {
        l.error = std::string(kCodecModule) + ": no symbol " + kCodecSymbol;
        return l;
    }
    const Codec* c = entry();
    if (!c || c->abi != kCodecAbi || !c->read || !c->write) {
        l.error = std::string(kCodecModule) + ": built for another planecast (codec ABI " +
                  std::to_string(c ? c->abi : 0) + ", expected " + std::to_string(kCodecAbi) + ")";
        return l;
    }
    l.codec = c;
    return l;
}

}  // namespace

const Codec& codec(const std::string& file) {
    static const Loaded loaded = load();  // once per process, thread-safe
    if (!loaded.codec)
        throw Error(Errc::Internal,
                    file + ": cannot load the image codec (OpenImageIO): " + loaded.error);
    return *loaded.codec;
}
#endif

}  // namespace planecast::imageio::detail
