// SPDX-License-Identifier: Apache-2.0 — libs/imageio/src/codec.cpp: loads the OpenImageIO codec
// module on the first image read or write (codec.hpp says why).
#include "codec.hpp"

#include <dlfcn.h>

namespace planecast::imageio::detail {
namespace {

struct Loaded {
    const Codec* codec = nullptr;
    std::string error;  // why it is not loaded
};

Loaded load() {
    Loaded l;
    // RTLD_LOCAL: OpenImageIO's symbols stay out of the global namespace; never dlclose'd
    // (OpenImageIO keeps static caches and threads until exit)
    void* handle = dlopen(kCodecModule, RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = dlerror();
        l.error = why ? why : "dlopen failed";
        return l;
    }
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

}  // namespace planecast::imageio::detail
