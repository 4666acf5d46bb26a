#!/bin/sh
# make check-examples: the library installed into a scratch prefix, the
# example built against it with pkg-config only, and its parameter file
# against the CLI's (the same quantities, values and provenance; only the
# creation times differ).
B=${1:-build}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "examples: FAIL: $*" >&2; exit 1; }
make -s install PREFIX="$T/prefix" BUILD="$B" >/dev/null || fail "make install"
export PKG_CONFIG_PATH="$T/prefix/lib/pkgconfig"
flags=$(pkg-config --cflags --libs matfit) || fail "pkg-config matfit"
cc -std=c11 -Wall -Wextra -Werror examples/batch_params.c $flags -o "$T/batch_params" ||
    fail "examples/batch_params.c does not build with: pkg-config --cflags --libs matfit"
# the shared library, not the static one, and its soname
LD_LIBRARY_PATH="$T/prefix/lib" ldd "$T/batch_params" | grep -q "libmatfit.so.0 => $T/prefix/lib" ||
    fail "the example is not linked to the installed libmatfit.so.0"
LD_LIBRARY_PATH="$T/prefix/lib" "$T/batch_params" datasets/cpla-ref "$T/lib" >/dev/null ||
    fail "the example failed on the reference batch"
"$B/matfit" batch --params-only datasets/cpla-ref -o "$T/cli" >/dev/null 2>&1 ||
    fail "matfit batch --params-only failed"
strip_times() { grep -v '"created"\|"time"' "$1"; }
strip_times "$T/lib/params.json" > "$T/a"; strip_times "$T/cli/params.json" > "$T/b"
cmp -s "$T/a" "$T/b" || { diff "$T/a" "$T/b" | head -20 >&2; fail "the library's params.json differs from the CLI's"; }
[ "$(wc -l < "$T/a")" -gt 100 ] || fail "an empty parameter file compared"
# the shell completions installed where bash-completion and zsh look, and
# bash's completing from the installed binary's own --help
bc="$T/prefix/share/bash-completion/completions/matfit"
[ -f "$bc" ] && [ -f "$T/prefix/share/zsh/site-functions/_matfit" ] ||
    fail "make install did not install the bash and zsh completions"
if command -v bash >/dev/null 2>&1; then
    got=$(PATH="$T/prefix/bin:$PATH" bash -c '. "$1"; COMP_WORDS=(matfit ba); COMP_CWORD=1; _matfit
        printf "%s\n" "${COMPREPLY[@]}"; COMP_WORDS=(matfit dsc --stri); COMP_CWORD=2; _matfit
        printf "%s\n" "${COMPREPLY[@]}"; COMP_WORDS=(matfit predict he); COMP_CWORD=2; _matfit
        printf "%s\n" "${COMPREPLY[@]}"; COMP_WORDS=(matfit dsc --kind d); COMP_CWORD=3; _matfit
        printf "%s\n" "${COMPREPLY[@]}"' _ "$bc")
    [ "$(printf '%s\n' "$got" | tr '\n' ' ')" = "batch --strict heating dsc " ] ||
        fail "bash completion: got '$got', expected batch, --strict, heating, dsc"
fi
if command -v zsh >/dev/null 2>&1; then
    zsh -n "$T/prefix/share/zsh/site-functions/_matfit" || fail "the zsh completion does not parse"
fi
echo "examples: the installed library (pkg-config) reproduces the CLI's params.json; the completions install and complete"
