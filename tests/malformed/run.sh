#!/usr/bin/env bash
# Runs posec on every malformed input listed in expected.tsv and checks that it fails cleanly.
# Usage: run.sh POSEC SOURCE_DIR [NAME...]   (NAMEs: run only those cases)
#
# For each case: the command runs in a scratch folder of its own (the working directory; {out} is
# out.csv there, and an existing file precious.out sits there too), under `timeout 20` and a 4 GB
# address-space limit, and must
#   - exit with status 2 (not 0, not 1, no signal, no time-out);
#   - print a line `posec: error: FILE:LOCATION...` naming the input as given and the expected
#     location, and holding the expected message text;
#   - print no sanitizer report (the script also runs on the AddressSanitizer build);
#   - leave the scratch folder as it found it: precious.out byte for byte, and no other file
#     (no output, no temporary `.NAME.posec-XXXXXX`).
# Prints one line per case, then `N passed, N failed`; exits 1 on any failure.
# POSEC_MALFORMED_KEEP=1 keeps the work folder (inputs made by generate.sh, each case's stdout and
# stderr) and prints where it is.
#
# expected.tsv: NAME<TAB>COMMAND<TAB>LOCATION<TAB>MESSAGE_SUBSTRING
#   NAME      a file in files/, or one that generate.sh makes
#   COMMAND   posec's arguments, split at spaces: {file} is the input, {out} is out.csv in the
#             scratch folder; a word holding a `/` that names a path under SOURCE_DIR is taken
#             from there (tests/fixtures/pose/skeleton.json)
#   LOCATION  LINE:COL or LINE (text formats; LINE accepts any column or none), a JSON pointer
#             (starting with `/`), or `-`: the error names the file only
#   MESSAGE_SUBSTRING  text the same error line must contain
set -uo pipefail
export LC_ALL=C

posec=${1:?usage: run.sh POSEC SOURCE_DIR [NAME...]}
source_dir=${2:?usage: run.sh POSEC SOURCE_DIR [NAME...]}
shift 2
only=("$@")
here="$source_dir/tests/malformed"
[[ -x $posec ]] || { echo "run.sh: $posec is not an executable" >&2; exit 2; }
posec=$(cd "$(dirname "$posec")" && pwd)/$(basename "$posec")

readonly time_limit=20
readonly memory_limit_kb=$((4 * 1024 * 1024))

work=$(mktemp -d "${TMPDIR:-/tmp}/posec-malformed.XXXXXX")
if [[ -n ${POSEC_MALFORMED_KEEP:-} ]]; then
  echo "run.sh: keeping $work" >&2
else
  trap 'rm -rf "$work"' EXIT
fi
mkdir -p "$work/generated" "$work/scratch" "$work/logs"
if ! bash "$here/generate.sh" "$work/generated"; then
  echo "run.sh: generate.sh failed" >&2
  exit 2
fi

# AddressSanitizer reserves terabytes of address space, so `ulimit -v` would stop it from
# starting: under ASan the same bound is its own hard RSS limit (it then reports and aborts).
sanitized=0
if grep -qa -m1 __asan_init "$posec"; then
  sanitized=1
  export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}hard_rss_limit_mb=$((memory_limit_kb / 1024))"
fi

passed=0
failed=0
failures=()

# Prints why stderr lacks the expected error line (nothing when it has it).
check_error_line() {
  local stderr_file=$1 file=$2 location=$3 message=$4
  local base="posec: error: $file" line rest
  while IFS= read -r line; do
    [[ $line == "$base"* ]] || continue
    rest=${line#"$base"}
    # rest becomes the message after the location, which must follow the file name directly.
    case $location in
      -)
        [[ $rest == ": "* && $rest != ": /"* ]] || continue
        rest=${rest#": "} ;;
      /*)
        [[ $rest == ": $location: "* ]] || continue
        rest=${rest#": $location: "} ;;
      *:*)
        [[ $rest == ":$location: "* ]] || continue
        rest=${rest#":$location: "} ;;
      *)
        [[ $rest == ":$location:"* ]] || continue
        rest=${rest#":$location:"}
        if [[ $rest =~ ^[0-9]+:\ (.*)$ ]]; then
          rest=${BASH_REMATCH[1]}
        elif [[ $rest == " "* ]]; then
          rest=${rest# }
        else
          continue
        fi ;;
    esac
    [[ $rest == *"$message"* ]] && return 0
  done < <(tr -d '\000' < "$stderr_file")
  if [[ $location == - ]]; then
    echo "no line \"$base: …$message…\""
  elif [[ $location == /* ]]; then
    echo "no line \"$base: $location: …$message…\""
  else
    echo "no line \"$base:$location…: …$message…\""
  fi
}

while IFS=$'\t' read -r name command location message extra; do
  [[ -z $name || $name == \#* ]] && continue
  if ((${#only[@]} > 0)); then
    wanted=0
    for n in "${only[@]}"; do [[ $n == "$name" ]] && wanted=1; done
    ((wanted)) || continue
  fi
  problems=()
  if [[ -z $command || -z $location || -z $message || -n ${extra:-} ]]; then
    problems+=("expected.tsv: expected NAME<TAB>COMMAND<TAB>LOCATION<TAB>MESSAGE_SUBSTRING")
  fi
  file=$here/files/$name
  [[ -e $file ]] || file=$work/generated/$name
  [[ -e $file ]] || problems+=("no input file $name in files/ or from generate.sh")

  scratch=$work/scratch/$name
  mkdir -p "$scratch"
  printf 'precious: %s\nthis file must survive every failed run\n' "$name" > "$scratch/precious.out"
  cp "$scratch/precious.out" "$work/logs/$name.precious"

  args=()
  read -r -a words <<< "$command"
  for word in "${words[@]}"; do
    word=${word//\{file\}/$file}
    word=${word//\{out\}/out.csv}
    if [[ $word == */* && $word != /* && -e $source_dir/$word ]]; then word=$source_dir/$word; fi
    args+=("$word")
  done

  status=0
  if ((${#problems[@]} == 0)); then
    (
      cd "$scratch" || exit 125
      ((sanitized)) || ulimit -v "$memory_limit_kb"
      exec timeout -k 5 "$time_limit" "$posec" "${args[@]}"
    ) < /dev/null > "$work/logs/$name.stdout" 2> "$work/logs/$name.stderr"
    status=$?
    stderr_file=$work/logs/$name.stderr

    if ((status == 124 || status == 137)); then
      problems+=("timed out after ${time_limit} s")
    elif ((status > 128)); then
      problems+=("killed by signal $((status - 128))")
    elif ((status != 2)); then
      problems+=("exit status $status, expected 2")
    fi
    if grep -qaE 'ERROR: [A-Za-z]+Sanitizer|runtime error:|SUMMARY: [A-Za-z]+Sanitizer|hard rss limit' "$stderr_file"; then
      problems+=("sanitizer report")
    fi
    if grep -qa '^posec: error: out of memory' "$stderr_file"; then
      problems+=("out of memory (over $((memory_limit_kb / 1024 / 1024)) GB)")
    fi
    why=$(check_error_line "$stderr_file" "$file" "$location" "$message")
    [[ -n $why ]] && problems+=("$why")
    if ! cmp -s "$scratch/precious.out" "$work/logs/$name.precious"; then
      problems+=("precious.out was changed or removed")
    fi
    left=$(cd "$scratch" && ls -A | grep -vx 'precious.out' | tr '\n' ' ')
    [[ -n $left ]] && problems+=("left behind: ${left% }")
  fi

  if ((${#problems[@]} == 0)); then
    passed=$((passed + 1))
    echo "ok     $name"
  else
    failed=$((failed + 1))
    failures+=("$name")
    summary=$(printf '%s; ' "${problems[@]}")
    echo "FAIL   $name: ${summary%; }"
    echo "       command: (cd SCRATCH && $(basename "$posec") ${args[*]//$source_dir\//})"
    if [[ -s ${stderr_file:-/dev/null} ]]; then
      tr -d '\000' < "$stderr_file" | head -n 4 | cut -c 1-300 | cat -v | sed 's/^/       stderr: /'
    fi
  fi
  rm -rf "$scratch"
  stderr_file=
done < "$here/expected.tsv"

echo "$passed passed, $failed failed"
if ((failed > 0)); then
  echo "failed: ${failures[*]}"
  exit 1
fi
exit 0
