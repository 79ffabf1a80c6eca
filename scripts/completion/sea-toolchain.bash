# Bash completion for the sea-toolchain tools: sea-sim, sea-chirp, sea-identify, sea-design, sea-run, sea-view.
# Installed as share/bash-completion/completions/<tool> (one copy per tool name, so bash-completion's lazy
# loader finds it); from a checkout: `source scripts/completion/sea-toolchain.bash` after bash-completion.
#
# The flags are read from the tool's own --help on first use (once per shell and tool), so the completion
# always offers exactly the flags that binary has, and knows which of them take a value (CLI11 prints a type
# after those: "--port TEXT") and their choices ("TEXT:{sign,saturation,implicit}"). What kind of value a flag
# takes is written here: --port completes serial ports and `sim`; logs are .csv, models, controllers and
# configs .json, plots .png.

declare -gA _sea_toolchain_flags=() _sea_toolchain_valued=() _sea_toolchain_choices=()

# _sea_toolchain_load <command>: parses `<command> --help` into the tables above (key: the command word).
_sea_toolchain_load() {
  local cmd=$1 line names type name
  [[ -n ${_sea_toolchain_flags[$cmd]+set} ]] && return 0
  local flags="" valued=" "
  while IFS= read -r line; do
    [[ $line =~ ^[[:space:]]+(-[^[:space:]]+)(\ ([^[:space:]]+))? ]] || continue
    names=${BASH_REMATCH[1]//,/ }
    type=${BASH_REMATCH[3]}
    flags+=" $names"
    [[ -z $type || $type == \[* ]] && continue  # a flag (at most a [default] after it)
    valued+="$names "
    if [[ $type =~ \{([^}]*)\} ]]; then
      for name in $names; do _sea_toolchain_choices[$cmd $name]=${BASH_REMATCH[1]//,/ }; done
    fi
  done < <("$cmd" --help 2>/dev/null)
  _sea_toolchain_flags[$cmd]=$flags
  _sea_toolchain_valued[$cmd]=$valued
}

# Serial ports that exist now, and `sim` (the in-process virtual SEA).
_sea_toolchain_ports() {
  local ports=(sim) p
  for p in /dev/ttyUSB* /dev/ttyACM* /dev/pts/[0-9]*; do
    [[ -e $p ]] && ports+=("$p")
  done
  COMPREPLY=($(compgen -W "${ports[*]}" -- "$cur"))
}

_sea_toolchain() {
  local cur prev words cword split
  _init_completion -s || return
  local cmd=$1 tool=${1##*/}
  _sea_toolchain_load "$cmd"

  if [[ ${_sea_toolchain_valued[$cmd]} == *" $prev "* ]]; then
    if [[ -n ${_sea_toolchain_choices[$cmd $prev]+set} ]]; then
      COMPREPLY=($(compgen -W "${_sea_toolchain_choices[$cmd $prev]}" -- "$cur"))
      return
    fi
    case $prev in
      --port) _sea_toolchain_ports ;;
      --config | --sim-config) _filedir json ;;
      --validate) _filedir csv ;;
      --plot) _filedir png ;;
      --plot-dir) _filedir -d ;;
      --link) _filedir ;;
      --view-address) COMPREPLY=($(compgen -W "127.0.0.1 ::1 0.0.0.0" -- "$cur")) ;;
      -o | --output)
        case $tool in
          sea-chirp | sea-run) _filedir csv ;;
          sea-identify | sea-design) _filedir json ;;
          *) _filedir ;;
        esac ;;
      --reference)
        if [[ $cur == file:* ]]; then
          local prefix=file:
          cur=${cur#file:}
          _filedir csv
          COMPREPLY=("${COMPREPLY[@]/#/$prefix}")
        else
          compopt -o nospace
          COMPREPLY=($(compgen -W "step: sine: square: zero file:" -- "$cur"))
          [[ ${COMPREPLY[*]} == zero ]] && compopt +o nospace
        fi ;;
    esac
    return  # numbers and other words: nothing to offer
  fi
  $split && return

  if [[ $cur == -* ]]; then
    COMPREPLY=($(compgen -W "${_sea_toolchain_flags[$cmd]}" -- "$cur"))
    return
  fi
  case $tool in
    sea-identify) _filedir csv ;;           # LOG.csv
    sea-design | sea-run) _filedir json ;;  # MODEL.json, controller.json
    sea-view) _filedir -d ;;                # the directory the tools wrote into
  esac
}

complete -F _sea_toolchain sea-sim sea-chirp sea-identify sea-design sea-run sea-view
