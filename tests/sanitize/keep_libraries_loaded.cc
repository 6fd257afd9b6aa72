// Linked into the test executables of sanitizer builds only: dlclose does nothing, so that
// LeakSanitizer still scans the globals of a library the Vulkan loader unloads. Mesa's
// lavapipe keeps allocations reachable only from its statics; once dlclose'd they read as
// leaks with no module name (2 x 128 bytes per process with mesa 22.3.6-1+deb12u2). The
// executable's definition interposes on libc's for every library it loads.
extern "C" int dlclose(void*) { return 0; }
