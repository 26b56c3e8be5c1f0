#!/usr/bin/env bash
# Regenerates docs/scenes.md from the declared parameters:
#   docs/generate_scenes.sh build/bin/hottear > docs/scenes.md
# The test docs.scenes_up_to_date fails when the file is out of date.
set -euo pipefail
hottear=${1:-build/bin/hottear}
cat <<'HEAD'
# Scene reference

Generated from the declared parameters by `docs/generate_scenes.sh` (do not
edit by hand; the test `docs.scenes_up_to_date` checks it). Every entry is
`set Entry = value` inside its `subsection`, or `--set "Section/Entry=value"`
on the command line. Units are in each entry's description.

## `hottear rve`

HEAD
"$hottear" rve --print-parameters --markdown
cat <<'MID'

## `hottear cast`

MID
"$hottear" cast --print-parameters --markdown
