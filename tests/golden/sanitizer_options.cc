// Linked into the golden tests only under ASan (tests/golden/CMakeLists.txt). These tests render
// in-process with Mesa's llvmpipe, and LeakSanitizer's stop-the-world tracer crashed at exit
// ("Tracer caught signal 11", no leak report) in 3 of the 42 when two ran at once, while each
// passed 4 of 4 alone: the tracer meeting llvmpipe's worker threads, not a finding. So they run
// with ASan and UBSan but without the exit-time leak scan; every other test keeps it (the e2e
// servers render with llvmpipe too and their scans pass).
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
