# One folder per plugin library; each folder's CMakeLists.txt calls emma_add_plugin() and emma_install_plugin().
# The plugins of the later issues (ur_ik, dls_ik, tube_envelope, esdf, emma_costs, ...) are added here.
add_subdirectory(ur_ik)
add_subdirectory(dls_ik)
add_subdirectory(tube_envelope)
add_subdirectory(esdf)
add_subdirectory(emma_costs)
add_subdirectory(lm_sparse)
add_subdirectory(nlopt_solver)
add_subdirectory(nullspace_interpolator)
add_subdirectory(base_mpc)
add_subdirectory(tracked_plant)
add_subdirectory(f3b_controller)
add_subdirectory(redyn)
