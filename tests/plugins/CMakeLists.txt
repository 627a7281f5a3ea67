# Per-plugin unit tests, and the conformance suites every plugin of a kind must pass.
add_subdirectory(ur_ik)
add_subdirectory(dls_ik)
add_subdirectory(ik_conformance)
add_subdirectory(tube_envelope)
add_subdirectory(esdf)
add_subdirectory(emma_costs)
