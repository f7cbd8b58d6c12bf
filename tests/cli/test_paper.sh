#!/bin/bash
# make paper keeps working: the worked examples script runs to the end.
set -u
. "$(dirname "$0")/lib.sh"
check "scripts/paper-examples.sh runs" scripts/paper-examples.sh "$WELDTRACK"
expect_out "-0.29146" scripts/paper-examples.sh "$WELDTRACK"
finish
