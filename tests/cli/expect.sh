#!/usr/bin/env bash
# expect.sh RC REGEX CMD...: run CMD, require exit status RC (a signal is always a failure) and REGEX in its output.
set -u
want_rc=$1; regex=$2; shift 2
out=$("$@" 2>&1); rc=$?
printf '%s\n' "$out" | head -n 40
if [ "$rc" -ge 128 ]; then echo "expect.sh: crashed (status $rc)"; exit 1; fi
if [ "$rc" -ne "$want_rc" ]; then echo "expect.sh: exit status $rc, wanted $want_rc"; exit 1; fi
if ! printf '%s\n' "$out" | grep -Eq -- "$regex"; then echo "expect.sh: output does not match '$regex'"; exit 1; fi
exit 0
