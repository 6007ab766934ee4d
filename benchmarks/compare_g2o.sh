#!/usr/bin/env bash
# cairn's defaults against g2o's best solver, whole processes from the same file, side by side.
#
#   benchmarks/compare_g2o.sh --g2o=PATH/bin/g2o --data_dir=DIR [--cairn_bin=build/examples]
#                             [--repetitions=3] [--solvers=gn_var_cholmod,lm_var_cholmod]
#                             [--markdown=FILE]
#
# For each .g2o and .graph file in DIR (TORO .graph files and edges-only files are first
# written as g2o files with vertices by cairn_optimize, untimed, so both read the same file) it
# runs, --repetitions times each:
#   g2o -solver S -i -1 -gain 1e-6 -ig 100 -o OUT FILE   for each solver S; g2o stops when an
#                                                        iteration's relative chi2 gain falls
#                                                        below 1e-6
#   cairn_optimize --input=FILE --output=OUT              (defaults: InitialGuess::kAuto,
#                                                        relative decrease 1e-6)
# and takes g2o's chi2 from its own log (-v, its last iteration), cairn's by evaluating its output
# (cairn_optimize --init=file --max_iterations=0; cairn's chi2 is g2o's, and it writes
# round-trip digits); the "g2o output chi2" column evaluates g2o's written estimate the same way
# (its vertices with the input's edges: what a user of its output file gets). Both run with OMP_NUM_THREADS=1 OMP_THREAD_LIMIT=1 (the latter caps
# CHOLMOD's OpenMP team, which OMP_NUM_THREADS does not; cairn's executables are serial anyway).
# g2o's "best" is its fastest solver whose chi2 is within 1e-5 of the lowest g2o reached. Prints a Markdown table: median wall seconds
# and user CPU seconds of each, their ratio (g2o / cairn: above 1, cairn is faster), the chi2s. g2o is the user's own build (RainerKuemmerle/g2o); nothing of it is part of cairn.
set -euo pipefail

g2o="" data_dir="" repetitions=3 solvers="gn_var_cholmod,lm_var_cholmod" markdown=""
cairn_bin="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/examples"
for arg in "$@"; do
  case "$arg" in
    --g2o=*) g2o="${arg#*=}" ;;
    --data_dir=*) data_dir="${arg#*=}" ;;
    --cairn_bin=*) cairn_bin="${arg#*=}" ;;
    --repetitions=*) repetitions="${arg#*=}" ;;
    --solvers=*) solvers="${arg#*=}" ;;
    --markdown=*) markdown="${arg#*=}" ;;
    *) echo "compare_g2o.sh: unknown argument '$arg'" >&2; exit 2 ;;
  esac
done
if [[ -z "$g2o" || -z "$data_dir" ]]; then
  echo "usage: compare_g2o.sh --g2o=PATH/bin/g2o --data_dir=DIR [--cairn_bin=DIR] [--repetitions=N]" >&2
  exit 2
fi
[[ -x "$g2o" ]] || { echo "compare_g2o.sh: $g2o is not an executable" >&2; exit 2; }
optimize="$cairn_bin/cairn_optimize"
[[ -x "$optimize" ]] || { echo "compare_g2o.sh: no $optimize (build cairn first)" >&2; exit 2; }
export OMP_NUM_THREADS=1 OMP_THREAD_LIMIT=1
# Absolute paths: the runs happen in the scratch directory (g2o writes debug.txt into its working
# directory when CHOLMOD fails).
g2o="$(realpath "$g2o")" data_dir="$(realpath "$data_dir")" optimize="$(realpath "$optimize")"

scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

# Runs "$@" in the scratch directory and prints "WALL USER" in seconds (bash's time, from the
# subshell's fork to the command's exit); fails when the command does. No launcher (env
# --chdir) in between: its own exec would add ~2 ms to both sides of a 10 ms run.
timed() {
  local TIMEFORMAT="%R %U" report
  report="$({ time (cd "$scratch" && "$@" > "$scratch/run.log" 2>&1); } 2>&1)" ||
    { tail -3 "$scratch/run.log" >&2; return 1; }
  echo "$report"
}

# The median of the numbers on stdin.
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# chi2 of a g2o file's own vertices (cairn's chi2 is g2o's; cairn writes round-trip digits).
chi2_of() {
  rm -f "$scratch/chi2.json"
  "$optimize" --input="$1" --init=file --max_iterations=0 --allow_no_convergence --summary_json="$scratch/chi2.json" > /dev/null 2>&1 ||
    { echo "compare_g2o.sh: cannot evaluate $1" >&2; return 1; }
  sed -E 's/.*"initial_chi2": *([^,}]*).*/\1/' "$scratch/chi2.json"
}

# g2o's own chi2 after its last iteration (its -v log): g2o writes 6 significant digits, too few
# to re-evaluate its output (information matrices even stop being positive definite).
g2o_final_chi2() { grep -o 'chi2= *[0-9.eE+-]*' "$scratch/run.log" | tail -1 | sed 's/chi2= *//'; }

# chi2 of the estimate g2o wrote ($1), evaluated like cairn's: its VERTEX and FIX lines with every
# other line of the input it read ($2), since the edges it rewrites have too few digits.
g2o_output_chi2() {
  { grep -E '^(VERTEX|FIX)' "$1"; grep -vE '^(VERTEX|FIX)' "$2"; } > "$scratch/g2o_estimate.g2o"
  chi2_of "$scratch/g2o_estimate.g2o"
}

# Median "WALL USER" over --repetitions runs of "$@".
median_run() {
  local walls=() users=() i report
  for ((i = 0; i < repetitions; ++i)); do
    report="$(timed "$@")" || return 1
    walls+=("${report% *}")
    users+=("${report#* }")
  done
  echo "$(printf '%s\n' "${walls[@]}" | median) $(printf '%s\n' "${users[@]}" | median)"
}

table="| dataset | g2o solver | g2o wall s | g2o CPU s | g2o chi2 | g2o output chi2 | cairn wall s | cairn CPU s | cairn chi2 | wall ratio | CPU ratio |
|---|---|---|---|---|---|---|---|---|---|---|"
echo "$table"
for input in "$data_dir"/*.g2o "$data_dir"/*.graph; do
  [[ -e "$input" ]] || continue
  name="$(basename "${input%.*}")"
  file="$input"
  # TORO files, and edges-only files (g2o drops edges whose vertices are missing), go to both
  # tools as a g2o file with vertices: cairn's reading of them (edges-only: a spanning tree).
  if [[ "$input" == *.graph ]] || ! grep -q '^VERTEX' "$input"; then
    file="$scratch/$name.g2o"
    "$optimize" --input="$input" --init=file --max_iterations=0 --allow_no_convergence --output="$file" > /dev/null
  fi

  best_solver="" best_wall="" best_user="" best_chi2=""
  declare -A wall_of=() user_of=() chi2_of_solver=()
  lowest=""
  for solver in ${solvers//,/ }; do
    report="$(median_run "$g2o" -v -solver "$solver" -i -1 -gain 1e-6 -ig 100 \
              -o "$scratch/g2o_$solver.g2o" "$file")" || { echo "| $name | $solver failed |"; continue; }
    wall_of[$solver]="${report% *}"
    user_of[$solver]="${report#* }"
    chi2_of_solver[$solver]="$(g2o_final_chi2)"
    if [[ -z "$lowest" ]] || awk -v a="${chi2_of_solver[$solver]}" -v b="$lowest" 'BEGIN { exit !(a < b) }'; then
      lowest="${chi2_of_solver[$solver]}"
    fi
  done
  for solver in "${!wall_of[@]}"; do
    awk -v a="${chi2_of_solver[$solver]}" -v b="$lowest" 'BEGIN { exit !(a <= b * (1 + 1e-5)) }' || continue
    if [[ -z "$best_wall" ]] || awk -v a="${wall_of[$solver]}" -v b="$best_wall" 'BEGIN { exit !(a < b) }'; then
      best_solver="$solver" best_wall="${wall_of[$solver]}" best_user="${user_of[$solver]}"
      best_chi2="${chi2_of_solver[$solver]}"
    fi
  done
  unset wall_of user_of chi2_of_solver
  g2o_output="$(g2o_output_chi2 "$scratch/g2o_$best_solver.g2o" "$file")" || g2o_output="nan"

  report="$(median_run "$optimize" --input="$file" --allow_no_convergence --output="$scratch/cairn.g2o")" || { echo "| $name | cairn failed |"; continue; }
  cairn_wall="${report% *}" cairn_user="${report#* }"
  cairn_chi2="$(chi2_of "$scratch/cairn.g2o")"
  row="$(awk -v n="$name" -v s="$best_solver" -v gw="$best_wall" -v gu="$best_user" -v gc="$best_chi2" \
             -v go="$g2o_output" -v cw="$cairn_wall" -v cu="$cairn_user" -v cc="$cairn_chi2" \
             'BEGIN { printf "| %s | %s | %.3f | %.3f | %.10g | %.10g | %.3f | %.3f | %.10g | %.2f | %.2f |", n, s, gw, gu, gc, go, cw, cu, cc, gw / cw, gu / cu }')"
  echo "$row"
  table+=$'\n'"$row"
done
[[ -z "$markdown" ]] || printf '%s\n' "$table" > "$markdown"
