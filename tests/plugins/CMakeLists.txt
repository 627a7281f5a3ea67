# Per-plugin unit tests, and the conformance suites every plugin of a kind must pass.
add_subdirectory(ur_ik)
