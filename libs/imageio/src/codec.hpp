// SPDX-License-Identifier: Apache-2.0 — libs/imageio/src/codec.hpp: the interface between
// planecast_imageio and its OpenImageIO codec, a separate module (libplanecast_imageio_oiio.so)
// that codec.cpp loads on the first image read or write: OpenImageIO's dependency tree (about
// 260 shared libraries: ffmpeg, OpenCV, OpenEXR, GDAL...) costs every process that maps it
// about half a second of relocation and static initialisers (docs/architecture.md), and most runs
// (--help, argument errors, scans, reports from cache) write no image. Private to the library.
#pragma once

#include <string>

#include <planecast/core/error.hpp>
#include <planecast/imageio/image.hpp>

namespace planecast::imageio::detail {

/// What a codec call gives back: Errc{} (0) and no message on success. No exception crosses the
/// module boundary.
struct CodecStatus {
    Errc code{};
    std::string message;  ///< without the file name (the caller names the file)
    bool ok() const noexcept { return code == Errc{}; }
};

/// The codec's entry points; `abi` is kCodecAbi of the module's build.
struct Codec {
    int abi;
    /// Writes `image` (checked writable) to `file` with OpenImageIO's writer `format` ("png",
    /// "tiff", "openexr"), then reads it back whole (a full disk leaves a cut file that close()
    /// does not report).
    CodecStatus (*write)(const std::string& file, const char* format, const Image& image);
    /// Reads `file` in its own pixel type (U8, U16 or F32) with its text metadata.
    CodecStatus (*read)(const std::string& file, Image& out);
};

/// Bumped whenever Codec, CodecStatus or Image change layout.
inline constexpr int kCodecAbi = 1;

/// The codec module's file name, found through the consumer's run path (CMake links every
/// consumer of planecast_imageio with -rpath BUILD/lib, where the module is built).
inline constexpr const char* kCodecModule = "libplanecast_imageio_oiio.so";
/// The one symbol the module exports.
inline constexpr const char* kCodecSymbol = "planecast_imageio_codec";

/// The codec, loaded on first use (thread-safe, never unloaded). Throws Error{Internal} naming
/// `file` and the module when the module cannot be loaded.
const Codec& codec(const std::string& file);

}  // namespace planecast::imageio::detail
