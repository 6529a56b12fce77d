# bash completion for posec (installed as share/bash-completion/completions/posec).
_posec() {
  local cur prev words cword
  _init_completion 2>/dev/null || {
    cur=${COMP_WORDS[COMP_CWORD]}
    prev=${COMP_WORDS[COMP_CWORD-1]}
    cword=$COMP_CWORD
    words=("${COMP_WORDS[@]}")
  }
  local commands="compile convert diff info jacobian ik render plot validate formats"
  local command=""
  local i
  for ((i = 1; i < cword; i++)); do
    case ${words[i]} in
      compile|convert|diff|info|jacobian|ik|render|plot|validate|formats) command=${words[i]}; break ;;
    esac
  done
  local input="--bvh-position --bvh-units --no-end-sites --trust-frame-data --root --animation"
  local edits="--frames --time --rename --rename-map --strip-prefix --drop --keep"
  local pipeline="-o --output --to --csv --precision --poses --euler-order --mesh --buffers --bind-frame --optimize --shell --quantize-rotations --compress
    --keep-constant --no-split --scale --up --name --limits --fps --resample
    --length-unit --out-dir --fail-fast --depfile -j --threads --help $input $edits"
  case $prev in
    --to) COMPREPLY=($(compgen -W "$(${words[0]} formats --names 2>/dev/null)" -- "$cur")); return ;;
    --csv) COMPREPLY=($(compgen -W "matrices positions" -- "$cur")); return ;;
    --limits) COMPREPLY=($(compgen -W "clamp warn error ignore" -- "$cur")); return ;;
    --mesh)
      if [[ $command == render ]]; then COMPREPLY=($(compgen -W "auto boxes none" -- "$cur")); else COMPREPLY=($(compgen -W "bones boxes none" -- "$cur")); fi
      return ;;
    --quantity) COMPREPLY=($(compgen -W "speed velocity acceleration angular-velocity angular-acceleration" -- "$cur")); return ;;
    --buffers) COMPREPLY=($(compgen -W "external embed" -- "$cur")); return ;;
    --compress) COMPREPLY=($(compgen -W "meshopt" -- "$cur")); return ;;
    --quantize-rotations) COMPREPLY=($(compgen -W "16 8" -- "$cur")); return ;;
    --quaternions) COMPREPLY=($(compgen -W "components increment" -- "$cur")); return ;;
    --view|--picture-view) COMPREPLY=($(compgen -W "front back left right top persp" -- "$cur")); return ;;
    --init) COMPREPLY=($(compgen -W "rest source" -- "$cur") $(compgen -f -- "$cur")); return ;;
    --up|--picture-up) COMPREPLY=($(compgen -W "y z" -- "$cur")); return ;;
    --bvh-position) COMPREPLY=($(compgen -W "replace add" -- "$cur")); return ;;
    --bvh-units|--length-unit|--units-a|--units-b) COMPREPLY=($(compgen -W "cm m mm in ft" -- "$cur")); return ;;
    --euler-order) COMPREPLY=($(compgen -W "xyz xzy yxz yzx zxy zyx" -- "$cur")); return ;;
    --out-dir) COMPREPLY=($(compgen -d -- "$cur")); return ;;
    -o|--output|--poses|--depfile|--pose-a|--pose-b|-s|--skeleton|--rename-map|--report|--picture) COMPREPLY=($(compgen -f -- "$cur")); return ;;
  esac
  if [[ -z $command ]]; then
    COMPREPLY=($(compgen -W "$commands --help --version --quiet" -- "$cur"))
    return
  fi
  if [[ $cur == -* ]]; then
    local options
    case $command in
      compile|convert) options=$pipeline ;;
      diff) options="--pose-a --pose-b --pos-tol --rot-tol --scale-tol --time-tol --resample --units-a --units-b
        --max-report --json --picture --picture-always --picture-size --picture-view --picture-up --help $input $edits" ;;
      info) options="--json --help $input $edits" ;;
      jacobian) options="--joint --point --quaternions -o --output --precision --limits --help $input $edits" ;;
      ik) options="--init --effectors --free --lock --two-bone --pole --limits --tolerance --angle-tolerance
        --max-iterations --restarts --length-scale --report $pipeline" ;;
      plot) options="--dofs --quantity --joints -o --output --to --width --height --title --help $input $edits" ;;
      render) options="-o --output --to --view --up --size --background --frame --frames --sheet --labels --trail
        --mesh --limits -j --threads --help $input" ;;
      formats) options="--names --help" ;;
      validate) options="--skeleton --help $input" ;;
    esac
    COMPREPLY=($(compgen -W "$options" -- "$cur"))
    return
  fi
  COMPREPLY=($(compgen -f -- "$cur"))
}
complete -o filenames -F _posec posec
