#!/usr/bin/env bash
# Adds to dist's generated Homebrew formula (FORMULA, edited in place) the lines that install
# the archive's man page and shell completions where Homebrew looks for them: dist's formula
# puts every file beyond the binary and the documents into pkgshare, off the man path and
# the completion folders. Run by the release's Homebrew publish job
# (.github/workflows/homebrew.yml) and checked by .ci/release. Fails, changing nothing, when
# the formula lacks the line it anchors on; running it twice changes nothing more.
set -euo pipefail
formula=${1:?usage: .ci/homebrew-formula.sh FORMULA}
anchor='    install_binary_aliases!'
grep -qx "$anchor" "$formula" || {
    echo "homebrew-formula: $formula has no line '$anchor' to add the installs after" >&2
    exit 1
}
grep -q 'man1.install "share/man/man1/relief.1"' "$formula" && exit 0
tmp=$(mktemp)
awk -v anchor="$anchor" '
    { print }
    $0 == anchor {
        print ""
        print "    # The man page and completions that relief ships in share/ (relief man, relief completions)."
        print "    man1.install \"share/man/man1/relief.1\""
        print "    bash_completion.install \"share/completions/relief.bash\" => \"relief\""
        print "    zsh_completion.install \"share/completions/_relief\""
        print "    fish_completion.install \"share/completions/relief.fish\""
    }
' "$formula" >"$tmp"
mv "$tmp" "$formula"
