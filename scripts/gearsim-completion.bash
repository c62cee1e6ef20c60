# bash completion for gearsim: subcommands, their flags, and file names where a value is a
# path. Installed as share/bash-completion/completions/gearsim; to use it from a checkout:
#   source scripts/gearsim-completion.bash
# tests/apps/completion_test.sh checks that every flag of every subcommand's --help is here.

_gearsim() {
  local cur prev sub i
  cur="${COMP_WORDS[COMP_CWORD]}"
  prev="${COMP_WORDS[COMP_CWORD-1]}"
  local subcommands="run ablate compare modes perturb sweep sensitivity calibrate merge keys config rig fmu"
  sub=""
  for ((i = 1; i < COMP_CWORD; i++)); do
    case "${COMP_WORDS[i]}" in
      run|ablate|compare|modes|perturb|sweep|sensitivity|calibrate|merge|keys|config|rig|fmu) sub="${COMP_WORDS[i]}"; break ;;
    esac
  done
  if [[ -z "$sub" ]]; then
    COMPREPLY=($(compgen -W "$subcommands --help --version" -- "$cur"))
    return
  fi
  # values of flags
  case "$prev" in
    --out)
      # a folder; gearsim fmu writes a file
      if [[ "$sub" == fmu ]]; then COMPREPLY=($(compgen -f -X '!*.fmu' -- "$cur") $(compgen -d -- "$cur"))
      else COMPREPLY=($(compgen -d -- "$cur")); fi
      return ;;
    --targets) COMPREPLY=($(compgen -f -X '!*.yaml' -- "$cur") $(compgen -d -- "$cur")); return ;;
    --format) COMPREPLY=($(compgen -W "h5 csv" -- "$cur")); return ;;
    --save-trials) COMPREPLY=($(compgen -W "selected tradeoff all" -- "$cur")); return ;;
    --continuation) COMPREPLY=($(compgen -W "none up down both" -- "$cur")); return ;;
    --method) COMPREPLY=($(compgen -W "sobol morris" -- "$cur")); return ;;
    --model) COMPREPLY=($(compgen -W "plant ishigami" -- "$cur")); return ;;
    --measured) COMPREPLY=($(compgen -f -X '!*.csv' -- "$cur") $(compgen -d -- "$cur")); return ;;
    --measures) COMPREPLY=($(compgen -f -X '!*.json' -- "$cur") $(compgen -d -- "$cur")); return ;;
    --param|--values)
      # numeric key paths, then =START:STOP:COUNT or =v1,v2
      local keys
      keys="$(gearsim keys 2> /dev/null | awk 'NR > 1 && $1 ~ /\./ && ($2 != "word" && $2 != "bool" && $2 != "file") {print $1 "="}')"
      compopt -o nospace 2> /dev/null
      COMPREPLY=($(compgen -W "$keys" -- "$cur"))
      return ;;
    --set)
      # key paths from the key table (the first column of gearsim keys), then =value
      local keys
      keys="$(gearsim keys 2> /dev/null | awk 'NR > 1 && $1 ~ /\./ {print $1 "="}')"
      compopt -o nospace 2> /dev/null
      COMPREPLY=($(compgen -W "$keys" -- "$cur"))
      return ;;
    --cases|--seed|--trials|--jobs|-j|--shard|--samples|--levels|--resamples|--conf-level) return ;;
  esac
  local flags=""
  case "$sub" in
    run) flags="--set --strict --out --format --save-trials --trials --kept-records-mib --check --no-rollback --force" ;;
    ablate) flags="--set --strict --out --check --force" ;;
    compare) flags="--set --strict --out --force" ;;
    modes) flags="--set --strict --out --force --gains" ;;
    perturb) flags="--set --strict --cases --seed --jobs -j --shard --out --trials --save-traces --force" ;;
    sweep) flags="--set --strict --param --values --learning --continuation --jobs -j --shard --out --force" ;;
    sensitivity) flags="--set --strict --method --param --samples --second-order --levels --seed --resamples --conf-level
                        --learning --model --jobs -j --shard --out --force" ;;
    rig)
      # rig init|report|status|select, then that one's flags
      local verb=""
      for ((i = 2; i < COMP_CWORD; i++)); do
        case "${COMP_WORDS[i]}" in init|report|status|select) verb="${COMP_WORDS[i]}"; break ;; esac
      done
      case "$verb" in
        "") flags="--help" ; [[ "$cur" != -* ]] && { COMPREPLY=($(compgen -W "init report status select" -- "$cur")); return; } ;;
        init) flags="--set --strict --out --force" ;;
        report) flags="--measured --measures" ;;
        *) flags="" ;;
      esac
      if [[ "$cur" != -* && -n "$verb" && "$verb" != init ]]; then COMPREPLY=($(compgen -d -- "$cur")); return; fi ;;
    calibrate) flags="--set --strict --targets --out --jobs -j --allow-unconverged --force" ;;
    merge) flags="--out --force" ;;
    fmu) flags="--set --strict --out --force" ;;
    keys) flags="--markdown --schema" ;;
    config) flags="--set --strict --resolved" ;;
  esac
  if [[ "$cur" == -* ]]; then
    COMPREPLY=($(compgen -W "$flags --help -h" -- "$cur"))
  elif [[ "$sub" == merge ]]; then
    COMPREPLY=($(compgen -d -- "$cur"))
  else
    COMPREPLY=($(compgen -f -X '!*.yaml' -- "$cur") $(compgen -f -X '!*.yml' -- "$cur") $(compgen -d -- "$cur"))
  fi
}
complete -F _gearsim gearsim
