# bash completion for matfit (installed by `make install` into
# PREFIX/share/bash-completion/completions/matfit).  The commands and each
# command's options are read from matfit's own --help at completion time,
# so they never fall behind the binary.

_matfit_commands()
{
    "${1:-matfit}" --help 2>/dev/null |
        awk '/^Commands:/ { f = 1; next } f && /^  [a-z]/ { print $1 } f && /^$/ { exit }'
}

_matfit()
{
    local cur prev cmd bin
    cur=${COMP_WORDS[COMP_CWORD]}
    prev=${COMP_WORDS[COMP_CWORD-1]}
    bin=${COMP_WORDS[0]}
    if [ "$COMP_CWORD" -eq 1 ]; then
        COMPREPLY=($(compgen -W "$(_matfit_commands "$bin") --help --version" -- "$cur"))
        return
    fi
    cmd=${COMP_WORDS[1]}
    case $cmd in
    help)
        [ "$COMP_CWORD" -eq 2 ] &&
            COMPREPLY=($(compgen -W "$(_matfit_commands "$bin")" -- "$cur"))
        return ;;
    predict)
        if [ "$COMP_CWORD" -eq 2 ]; then
            COMPREPLY=($(compgen -W "heating bending lock transient" -- "$cur"))
            return
        fi ;;
    archive)
        if [ "$COMP_CWORD" -eq 2 ]; then
            COMPREPLY=($(compgen -W "add list show export remove" -- "$cur"))
            return
        fi ;;
    esac
    # values the options take from a fixed set
    case $prev in
    --kind) COMPREPLY=($(compgen -W "tensile dsc tma resistance uniaxial joule bending" -- "$cur")); return ;;
    --format) COMPREPLY=($(compgen -W "calculix abaqus ansys" -- "$cur")); return ;;
    --segment) COMPREPLY=($(compgen -W "heating cooling last-heating all" -- "$cur")); return ;;
    --delimiter) COMPREPLY=($(compgen -W "tab space , ; |" -- "$cur")); return ;;
    --uncertainty) COMPREPLY=($(compgen -W "linear mc none" -- "$cur")); return ;;
    --rules) COMPREPLY=($(compgen -W "all we 1 1,2,5,6" -- "$cur")); return ;;
    --encoding) COMPREPLY=($(compgen -W "UTF-8 UTF-16 CP1252 GBK SHIFT_JIS ISO-8859-1" -- "$cur")); return ;;
    esac
    case $cur in
    -*)
        COMPREPLY=($(compgen -W "$("$bin" help "$cmd" 2>/dev/null |
            grep -oE -- '--[a-z][a-z0-9-]*' | sort -u) -o -q -h" -- "$cur")) ;;
    *)
        COMPREPLY=($(compgen -f -- "$cur")) ;;
    esac
}
complete -o filenames -o bashdefault -F _matfit matfit
