#!/usr/bin/env bash
# Help as a new user meets it: usage names `preylab` (not the build path), text wraps to the
# terminal, `preylab help CMD` equals `CMD --help`, unknown commands get the valid ones; the
# generated man pages cover every command and render without groff warnings; the bash and zsh
# completions complete commands, options and option values.
# Usage: cli_help_test.sh PREYLAB GENERATED_DIR
set -uo pipefail
preylab="$1"
generated="$2"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# 1. Usage line and wrapping.
COLUMNS=80 "$preylab" --help > "$work/top.txt" || fail "--help exit $?"
grep -q '^Usage: preylab ' "$work/top.txt" || fail "usage does not say 'preylab': $(head -3 "$work/top.txt")"
grep -q "$(dirname "$preylab")" "$work/top.txt" && fail "usage shows the build path"
for width in 80 100; do
  COLUMNS=$width "$preylab" validate --help > "$work/validate$width.txt" || fail "validate --help"
  longest=$(awk '{ if (length($0) > n) n = length($0) } END { print n }' "$work/validate$width.txt")
  ((longest <= width)) || fail "validate --help has a line of $longest columns at COLUMNS=$width"
  ((longest > width - 15)) || fail "validate --help does not use the width: $longest of $width"
done
grep -q '^Usage: preylab validate ' "$work/validate80.txt" || fail "subcommand usage"

# 2. `preylab help CMD` is `CMD --help`.
COLUMNS=80 "$preylab" help validate > "$work/help_validate.txt" || fail "help validate exit $?"
cmp -s "$work/help_validate.txt" "$work/validate80.txt" || fail "help validate differs from validate --help"
COLUMNS=80 "$preylab" help stats friedman > "$work/h.txt" || fail "help stats friedman"
grep -q '^Usage: preylab stats friedman' "$work/h.txt" || fail "help stats friedman usage"
COLUMNS=80 "$preylab" help > "$work/help_top.txt" || fail "help exit"
grep -q '^Usage: preylab ' "$work/help_top.txt" || fail "help prints the top-level help"
"$preylab" help nosuch > /dev/null 2> "$work/err.txt"
[[ $? -eq 1 ]] || fail "help nosuch should exit 1"
grep -q "valid commands: .*import" "$work/err.txt" || fail "help nosuch lists commands: $(cat "$work/err.txt")"

# 3. Unknown and missing commands.
"$preylab" foo > /dev/null 2> "$work/err.txt"
[[ $? -eq 1 ]] || fail "'preylab foo' should exit 1"
grep -q "unknown command 'foo'" "$work/err.txt" || fail "unknown command message: $(cat "$work/err.txt")"
grep -q "validate" "$work/err.txt" || fail "unknown command lists the valid ones"
"$preylab" stats fridman > /dev/null 2> "$work/err.txt"
grep -q "did you mean 'friedman'" "$work/err.txt" || fail "near miss suggestion: $(cat "$work/err.txt")"
"$preylab" > /dev/null 2> "$work/err.txt"
[[ $? -eq 1 ]] || fail "'preylab' alone should exit 1"
grep -q "needs a command: import" "$work/err.txt" || fail "missing command message: $(cat "$work/err.txt")"
grep -q 'see `preylab help`$' "$work/err.txt" || fail "missing command hint: $(cat "$work/err.txt")"
"$preylab" stats > /dev/null 2> "$work/err.txt"
grep -q 'needs a command: friedman, .*; see `preylab help stats`$' "$work/err.txt" ||
  fail "missing subcommand message: $(cat "$work/err.txt")"

# 4. Man pages: one per command, each renders cleanly.
man_dir="$generated/man"
[[ -f "$man_dir/preylab.1.gz" ]] || fail "no preylab.1.gz in $man_dir"
source "$generated/completions/preylab"
pages=0
for node in "${!_preylab_commands[@]}"; do
  page="$man_dir/${node// /-}.1.gz"
  [[ -f "$page" ]] || { fail "no man page for '$node' ($page)"; continue; }
  pages=$((pages + 1))
  if command -v groff > /dev/null; then
    warnings=$(zcat "$page" | groff -man -Tutf8 -ww -z 2>&1)
    [[ -z "$warnings" ]] || fail "groff warnings in $page: $warnings"
  fi
  zcat "$page" | grep -q '^\.SH NAME' || fail "$page has no NAME"
done
((pages >= 15)) || fail "only $pages man pages"
if command -v man > /dev/null; then
  MANWIDTH=80 man -l "$man_dir/preylab-validate.1.gz" 2> /dev/null | grep -q -- '--fail-on' ||
    fail "man preylab-validate does not show --fail-on"
else
  echo "skip: man not installed, man -l not checked"
fi

# 5. bash completion.
complete_words() {  # COMP_WORDS from the arguments, the last one being the word completed
  COMP_WORDS=("$@")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  _preylab
  echo "${COMPREPLY[*]}"
}
[[ " $(complete_words preylab val) " == *" validate "* ]] || fail "bash: 'val' -> validate"
[[ " $(complete_words preylab stats f) " == *" friedman "* ]] || fail "bash: 'stats f' -> friedman"
[[ " $(complete_words preylab validate --fa) " == *" --fail-on "* ]] || fail "bash: --fa -> --fail-on"
got=$(complete_words preylab validate --fail-on "")
[[ " $got " == *" contradicted "* && " $got " == *" inconclusive "* ]] || fail "bash: --fail-on values: $got"
[[ " $(complete_words preylab help --completion z) " == *" zsh "* ]] || fail "bash: help --completion values"

# 6. zsh completion: valid syntax and the same command table.
if command -v zsh > /dev/null; then
  zsh -n "$generated/completions/_preylab" || fail "zsh: syntax error in _preylab"
  got=$(zsh -c 'compdef() { :; }; source "$1"; print -r -- ${_preylab_commands[preylab]}' zsh \
    "$generated/completions/_preylab")
  [[ " $got " == *" import "* && " $got " == *" validate "* ]] || fail "zsh: command table: $got"
  cmp -s <("$preylab" help --completion zsh) "$generated/completions/_preylab" ||
    fail "help --completion zsh differs from the installed file"
else
  echo "skip: zsh not installed, zsh completion not checked"
fi

if ((failures > 0)); then
  echo "$failures check(s) failed"
  exit 1
fi
echo "cli help: all checks passed ($pages man pages)"
