# Runtime options of the sanitizer build, sourced by scripts/test-sanitizers.sh
# and scripts/fuzz.sh. $root is the repository.
#
# Embree and TBB come from Debian uninstrumented. AddressSanitizer still sees
# every allocation they make through malloc and every access our code makes
# to their memory; it cannot see their own out-of-bounds accesses, which is
# theirs to test. LeakSanitizer stays on: leaks of our own are bugs, and
# lsan.supp names the libraries whose allocations are not ours to free.
sanitizers_dir="$root/tests/sanitizers"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export LSAN_OPTIONS="suppressions=$sanitizers_dir/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
