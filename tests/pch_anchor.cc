// The target that builds the suites' shared precompiled header (tests/CMakeLists.txt); its
// program is GoogleTest's main with no test.
