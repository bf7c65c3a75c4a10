#!/bin/sh
# embed.sh NAME FILE: FILE's text as the C string `const char NAME[]` (stdout), for a file the
# program writes out whole (report/viewer.js). Backslashes, quotes and '?' (trigraphs) escaped.
set -eu
name=$1
file=$2
printf '/* generated from %s by scripts/embed.sh: do not edit */\n' "$file"
printf 'extern const char %s[];\nconst char %s[] =\n' "$name" "$name"
sed -e 's/\\/\\\\/g' -e 's/"/\\"/g' -e 's/?/\\?/g' -e 's/^/    "/' -e 's/$/\\n"/' "$file"
printf '    ;\n'
