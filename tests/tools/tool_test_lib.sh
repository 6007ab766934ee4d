# Sourced by the tool tests (tests/tools/*.sh): their scratch directory and the JSON the tools
# write (one object on one line, cairn/cli/json_output.h).

# Makes DIR a fresh, empty directory and enters it: enter_fresh_dir DIR
enter_fresh_dir() {
  rm -rf "$1"
  mkdir -p "$1"
  cd "$1"
}

# The value of "KEY" in a one-line JSON file, as written (a string keeps its quotes):
# field FILE KEY
field() { sed -E "s/.*\"$2\": *([^,}]*).*/\1/" "$1"; }
