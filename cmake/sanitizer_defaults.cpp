// Default sanitizer options, compiled into every executable of a sanitizer or
// fuzzing build (PROCLOD_SANITIZE, PROCLOD_FUZZ). ASAN_OPTIONS and
// UBSAN_OPTIONS in the environment are read after these and override them.
//
// intercept_tls_get_addr=0: up to LLVM 16 the runtime's __tls_get_addr
// interceptor takes a dynamic TLS block whose address is 16 bytes past a page
// boundary for one with a pre-2.25 glibc header, and reads the two words before
// it as the block's bounds. glibc 2.36 has no such header, so when a malloc'd
// block lands there by chance, LeakSanitizer's stop-the-world tracer reads a
// wild range at exit and dies ("Tracer caught signal 11"). Mesa's drivers, which
// the render tests dlopen, use dynamic TLS, so any of those tests could fail
// that way after passing. Without the interceptor, the block is still heap
// memory reachable from the thread's vector of TLS blocks, so leak checking of
// our own allocations is unchanged.

extern "C" {

__attribute__((used, visibility("default"))) const char* __asan_default_options() {
    return "intercept_tls_get_addr=0";
}

__attribute__((used, visibility("default"))) const char* __ubsan_default_options() {
    return "print_stacktrace=1";
}

}
