#!/bin/sh
# check-deps.sh [ROOT]: the project's include rules (DESIGN.md's layout). Every #include "..."
# of a source or header under ROOT (default: this checkout) must name a file its folder may use:
#
#   core/     core/
#   lumped/   core/ lumped/ report/
#   report/   core/ report/
#   fe/       core/ fe/ report/ bridge/condensed.h     (never mbd/: the MBD is another stage)
#   mbd/      core/ mbd/ report/ bridge/condensed.h    (never fe/)
#   bridge/   core/ bridge/ mbd/ fe/ report/           (condensed.[ch]: core/ only)
#   pipeline/ core/ pipeline/ bridge/ mbd/ fe/ lumped/ report/
#   cli/      core/ cli/ pipeline/ bridge/ mbd/ fe/ lumped/ report/, no stage's private header
#             (*_impl.h, inp_impl.h)
#   scripts/  core/
#
# tests/ and bench/ may include anything. Prints every broken rule as file:line and exits 1.
root=${1:-$(dirname "$0")/..}
cd "$root" || exit 2
bad=0
for f in core/*.[ch] lumped/*.[ch] report/*.[ch] fe/*.[ch] mbd/*.[ch] bridge/*.[ch] \
         pipeline/*.[ch] cli/*.[ch] scripts/*.[ch]; do
    [ -f "$f" ] || continue
    dir=${f%%/*}
    allow=
    case "$dir" in
    core) allow="core/" ;;
    lumped) allow="core/ lumped/ report/" ;;
    report) allow="core/ report/" ;;
    fe) allow="core/ fe/ report/ bridge/condensed.h" ;;
    mbd) allow="core/ mbd/ report/ bridge/condensed.h" ;;
    bridge) allow="core/ bridge/ mbd/ fe/ report/" ;;
    pipeline) allow="core/ pipeline/ bridge/ mbd/ fe/ lumped/ report/" ;;
    cli) allow="core/ cli/ pipeline/ bridge/ mbd/ fe/ lumped/ report/" ;;
    scripts) allow="core/" ;;
    esac
    case "$f" in bridge/condensed.[ch]) allow="core/ bridge/condensed.h" ;; esac
    # each quoted include, resolved against the including file's folder
    out=$(awk -v dir="$dir" -v allow="$allow" -v file="$f" '
        /^[ \t]*#[ \t]*include[ \t]*"/ {
            s = $0; sub(/^[^"]*"/, "", s); sub(/".*$/, "", s)
            p = dir "/" s
            while (sub(/[^\/]+\/\.\.\//, "", p)) ;
            ok = 0
            n = split(allow, a, " ")
            for (i = 1; i <= n; i++) {
                if (substr(a[i], length(a[i])) == "/") { if (index(p, a[i]) == 1) ok = 1 }
                else if (p == a[i]) ok = 1
            }
            if (dir == "cli" && p ~ /_impl\.h$/) ok = 0
            if (!ok) printf "%s:%d: includes %s (%s/ may include: %s)\n", file, NR, p, dir, allow
        }' "$f")
    if [ -n "$out" ]; then
        echo "$out"
        bad=1
    fi
done
[ $bad -eq 0 ] && echo "check-deps: every include follows the layout's rules"
exit $bad
