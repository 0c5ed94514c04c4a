# Runtime options of the sanitizer build, sourced by scripts/test-sanitizers.sh
# and scripts/fuzz.sh.
#
# Embree and TBB come from Debian uninstrumented. AddressSanitizer still sees
# every allocation they make through malloc and every access our code makes
# to their memory; it cannot see their own out-of-bounds accesses, which is
# theirs to test. LeakSanitizer stays on and needs no suppressions: the whole
# suite, Embree devices and TBB's worker threads included, ends with nothing
# leaked (TBB's thread-local pools are still reachable at exit, which
# LeakSanitizer does not count). Every report stops the run with an error.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
