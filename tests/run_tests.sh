#!/bin/sh
# Runs every test suite of one build folder from the repository root and adds up their results.
#     sh tests/run_tests.sh BUILD_DIR        (make test does this for build, build/debug, build/sanitize)
# Each suite prints a doctest-style summary ("[doctest] test cases: 63 | 62 passed | 1 failed | 0 skipped").
# A suite that exits non-zero without a summary crashed and counts as 1 failed case. A test case that skips
# itself says so in a message starting "skipped:" ("MESSAGE: skipped: ../shared/data is absent"); doctest
# counts it as passed, here it counts as skipped, not passed. The line before the last gives the skipped
# cases ("K skipped (no ../shared/data)"); the last line is always "N passed, M failed" over all test cases;
# the exit status is 1 if anything failed.
set -u

build=${1:-build}
build=${build%/}
esc=$(printf '\033')
tmp=$(mktemp -d "${TMPDIR:-/tmp}/skelfit_tests.XXXXXX") || exit 2
trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT TERM
: >"$tmp/summary"

cases_passed=0
cases_failed=0
skipped_data=0
skipped_other=0
asserts_passed=0
asserts_failed=0

# Adds one line to the summary and the counts: record LABEL PASSED FAILED ASSERTS_PASSED ASSERTS_FAILED NOTE
record() {
	cases_passed=$((cases_passed + $2))
	cases_failed=$((cases_failed + $3))
	asserts_passed=$((asserts_passed + $4))
	asserts_failed=$((asserts_failed + $5))
	printf '  %-24s %s passed, %s failed; assertions %s passed, %s failed%s\n' "$1" "$2" "$3" "$4" "$5" "$6" \
		>>"$tmp/summary"
}

# Runs a suite with its output shown as it comes, then parses its summary: run_suite LABEL COMMAND...
run_suite() {
	label=$1
	shift
	log="$tmp/$label.log"
	printf '== %s\n' "$*"
	{
		"$@" 2>&1
		echo $? >"$tmp/rc"
	} | tee "$log"
	rc=$(cat "$tmp/rc")
	# The last "test cases:" and "assertions:" lines, colour codes removed: found passed failed apassed afailed,
	# then the cases that skipped themselves (a "skipped:" message and no error) for want of the data and for
	# other reasons (with the summary's own skipped count).
	# shellcheck disable=SC2046
	set -- $(sed "s/${esc}\[[0-9;]*m//g" "$log" | awk '
		function num(s) { gsub(/[^0-9]/, "", s); return s + 0 }
		/^TEST CASE:/ { name = $0 }
		/MESSAGE: skipped:/ { skip[name] = index($0, "../shared/data") ? "data" : "other" }
		/ERROR:/ { error[name] = 1 }
		/test cases:/ { split($0, p, "|"); found = 1; tp = num(p[2]); tf = num(p[3]); ts = num(p[5]) }
		/assertions:/ { split($0, p, "|"); ap = num(p[2]); af = num(p[3]) }
		END {
			for (n in skip) if (!(n in error)) { if (skip[n] == "data") sd++; else so++ }
			print found + 0, tp + 0, tf + 0, ap + 0, af + 0, sd + 0, so + 0, ts + 0
		}')
	found=$1
	passed=$(($2 - $6 - $7))
	[ "$passed" -ge 0 ] || passed=0
	failed=$3
	skipped_data=$((skipped_data + $6))
	skipped_other=$((skipped_other + $7 + $8))
	note=""
	if [ $(($6 + $7 + $8)) -gt 0 ]; then
		note="; $(($6 + $7 + $8)) skipped"
	fi
	if [ "$found" -eq 0 ]; then
		failed=$((failed + 1))
		note="$note (exit status $rc and no summary: crashed)"
	elif [ "$rc" -ne 0 ] && [ "$failed" -eq 0 ]; then
		failed=1
		note="$note (exit status $rc after a clean summary, e.g. a sanitizer or leak report)"
	fi
	record "$label" "$passed" "$failed" "$4" "$5" "$note"
}

# The two doctest binaries: internals first (cheapest to diagnose), then the public API, tools and data.
for name in skelfit_internal_tests skelfit_tests; do
	if [ -x "$build/$name" ]; then
		run_suite "$name" "$build/$name"
	else
		printf '== %s: missing\n' "$build/$name"
		record "$name" 0 1 0 0 " (binary missing)"
	fi
done

# The ctypes test of the shared library; an ASan build's .so cannot be dlopen'ed by python3 without LD_PRELOAD.
case $build in
*sanitize)
	printf '== tests/test_ctypes.py: skipped (sanitize build)\n'
	printf '  %-24s skipped (an ASan libskelfit.so cannot be loaded by python3 without LD_PRELOAD)\n' \
		test_ctypes.py >>"$tmp/summary"
	;;
*)
	if command -v python3 >/dev/null 2>&1; then
		run_suite test_ctypes.py python3 tests/test_ctypes.py "$build/libskelfit.so"
	else
		printf '== tests/test_ctypes.py: skipped (no python3)\n'
		printf '  %-24s skipped (no python3 on PATH)\n' test_ctypes.py >>"$tmp/summary"
	fi
	;;
esac

# The C99 header check is a compile step of make test; report whether its object is there.
if [ -f "$build/c99_check.o" ]; then
	printf '  %-24s compiled (skelfit.hpp is valid C99, struct layouts as asserted)\n' c99_check.c >>"$tmp/summary"
fi

printf -- '-- summary of %s\n' "$build"
cat "$tmp/summary"
printf 'assertions: %s passed, %s failed\n' "$asserts_passed" "$asserts_failed"
# The skipped cases, by reason, on the line before the last.
skipped_line="$((skipped_data + skipped_other)) skipped"
if [ "$skipped_data" -gt 0 ]; then
	skipped_line="$skipped_data skipped (no ../shared/data)"
	if [ "$skipped_other" -gt 0 ]; then
		skipped_line="$skipped_line, $skipped_other skipped otherwise (see their 'skipped:' messages)"
	fi
elif [ "$skipped_other" -gt 0 ]; then
	skipped_line="$skipped_other skipped (see their 'skipped:' messages)"
fi
printf '%s\n' "$skipped_line"
printf '%s passed, %s failed\n' "$cases_passed" "$cases_failed"
[ "$cases_failed" -eq 0 ]
