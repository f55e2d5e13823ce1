#!/bin/sh
# Hygiene (issue 25): no program of ours is started through a shell. std::system and popen appear
# nowhere in libs/, apps/ or python/; posix_spawn only in the one process runner
# (libs/core/src/process.cpp); `sh -c` only where planecast-listen --on-study runs the user's own
# command line by design (libs/net/src/listen.cpp, docs/net.md; unit tests may start `sh -c` as
# the program under test). Run from the source tree (or
# give it as $1); prints each offending line and exits 1.
cd "${1:-.}" || exit 2
files=$(find libs apps python -name '*.cpp' -o -name '*.hpp' -o -name '*.c' -o -name '*.h')
status=0
report() {
    # $1: what is wrong, $2: extended regex, $3: the files allowed (extended regex, or nothing)
    hits=$(printf '%s\n' "$files" | xargs grep -nE "$2" /dev/null | grep -vE "^(${3:-/dev/null}):")
    if [ -n "$hits" ]; then
        printf '%s\n%s\n' "$1:" "$hits"
        status=1
    fi
}
report "std::system or popen (use core::run_process)" '\b(std::)?system *\(|\bpopen *\('
report "posix_spawn outside the process runner (use core::run_process)" \
    '\bposix_spawnp? *\(' libs/core/src/process.cpp
report "a shell started (use core::run_process with an argv vector)" \
    '"(/bin/)?sh", *"-c"|exec[lv]p? *\( *"/bin/(ba)?sh"' 'libs/net/src/listen.cpp|libs/[a-z]+/test/.*'
exit $status
