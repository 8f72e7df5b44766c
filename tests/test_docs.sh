#!/usr/bin/env bash
# The documentation is inside the repository and every citation of it resolves.
#
#   tests/test_docs.sh SOURCE_DIR
#
# (a) No file outside docs/ points to the design notes kept beside the repository, in the parent
#     folder's design-notes folder (its name is put together below, so that this file does not
#     point there itself).
# (b) Every citation of docs/MATH.md ("MATH 1a", "MATH.md 1c", "MATH.md section 2",
#     "MATH.md sections 0, 1, 1a", "MATH.md 1a-1b", "MATH.md §1b", also when a comment wraps the
#     line after "MATH") names sections that are headings of docs/MATH.md ("## 1. ...",
#     "### 1a. ..."). "MATH x" with a letter, as in the audit files' legend, is not a citation.
# Prints one "FAIL: FILE:LINE: ..." line per problem and exits 1, or prints a summary and exits 0.
# Files: `git ls-files` of SOURCE_DIR, or every file under it when it is not a git checkout.
set -euo pipefail
export LC_ALL=C

src=${1:?usage: test_docs.sh SOURCE_DIR}
cd "$src"
self=tests/test_docs.sh

files=()
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    while IFS= read -r -d '' f; do files+=("$f"); done < <(git ls-files -z)
else
    while IFS= read -r -d '' f; do files+=("${f#./}"); done < <(find . \( -name .git -o -name 'build*' \) -prune -o -type f -print0)
fi

# Text files only (grep -I skips binary ones), that exist, other than this script.
text=()
for f in "${files[@]}"; do
    [[ -f $f && $f != "$self" ]] && text+=("$f")
done
if ((${#text[@]})); then
    mapfile -t text < <(printf '%s\0' "${text[@]}" | xargs -0 grep -I -l -e '' -- 2>/dev/null || true)
fi

if [[ ! -f docs/MATH.md ]]; then
    echo "FAIL: docs/MATH.md: missing"
    exit 1
fi

outside="sha""red"
awk -v math=docs/MATH.md -v outside="$outside" '
BEGIN {
    KEY = "((sections?|§)[ \t]*)?"
    TOK = "[0-9]+[a-z]?"
    SEP = "[ \t]*(,|-|–|and)[ \t]*"
    LIST = TOK "(" SEP TOK ")*"
    CIT = "MATH(\\.md)?[ \t]*" KEY LIST
    TAIL = "MATH(\\.md)?[ \t]*" KEY "$"
    problems = 0; ncit = 0; nfiles = 0
    # The sections: headings "## 1. ...", "### 1a. ..." of docs/MATH.md.
    while ((getline h < math) > 0) {
        ++hl
        if (match(h, /^##+[ \t]+[0-9]+[a-z]?\./)) {
            sub(/^##+[ \t]+/, "", h); sub(/\..*$/, "", h)
            if (h in section) fail(math, hl, "section " h " is defined twice")
            section[h] = 1
        }
    }
    close(math)
}
function fail(file, line, what) { printf "FAIL: %s:%d: %s\n", file, line, what; ++problems }
function word(c) { return c ~ /[A-Za-z0-9_]/ }
# One citation: its text (for messages) and the section list in it.
function cite(text, list, file, line,    n, i, t) {
    if (!(file in cited)) { cited[file] = 1; ++nfiles }
    ++ncit
    gsub(SEP, " ", list)
    n = split(list, t, " ")
    for (i = 1; i <= n; ++i)
        if (!(t[i] in section)) { fail(file, line, "citation \"" text "\": docs/MATH.md has no section " t[i]) }
}
FNR == 1 { pend = 0 }
{
    # (b) a citation wrapped after "MATH" on the previous line
    if (pend) {
        t = $0; sub(/^[ \t]*(\*+|\/\/+|#+|;+)?[ \t]*/, "", t)
        if (match(t, "^" KEY LIST) && !word(substr(t, RLENGTH + 1, 1))) {
            m = substr(t, 1, RLENGTH); l = m; sub("^" KEY, "", l)
            cite(pend_text " " m, l, FILENAME, FNR - 1)
        }
        pend = 0
    }
    # (a) references outside the repository
    if (FILENAME !~ /^docs\// && match($0, "(\\.\\./" outside "|" outside "/design)[^ \t`\"'\''),;]*"))
        fail(FILENAME, FNR, "citation \"" substr($0, RSTART, RLENGTH) "\" points outside the repository")

    rest = $0; off = 0
    while (match(rest, CIT)) {
        s = RSTART; len = RLENGTH
        before = s + off > 1 ? substr($0, s + off - 1, 1) : ""
        after = substr(rest, s + len, 1)
        m = substr(rest, s, len)
        if (!word(before)) {
            l = m; sub("^MATH(\\.md)?[ \t]*" KEY, "", l)
            if (word(after)) fail(FILENAME, FNR, "citation \"" m after "...\" is malformed")
            else cite(m, l, FILENAME, FNR)
        }
        off += s + len - 1; rest = substr(rest, s + len)
    }
    if (match($0, TAIL) && !word(RSTART > 1 ? substr($0, RSTART - 1, 1) : "")) {
        pend = 1; pend_text = substr($0, RSTART, RLENGTH); sub(/[ \t]+$/, "", pend_text)
    }
}
END {
    if (problems) { printf "docs: %d problem%s\n", problems, problems == 1 ? "" : "s"; exit 1 }
    printf "docs: %d citations in %d files resolve\n", ncit, nfiles
}
' "${text[@]}" /dev/null
