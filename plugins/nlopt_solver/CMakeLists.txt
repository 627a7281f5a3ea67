# NLopt is needed by this plugin only. Its package ships two configs (nlopt, nlopt_cxx); either provides the C
# API the plugin uses.
find_package(NLopt 2.7 REQUIRED CONFIG)
if(TARGET NLopt::nlopt)
  set(EMMA_NLOPT_TARGET NLopt::nlopt)
else()
  set(EMMA_NLOPT_TARGET NLopt::nlopt_cxx)
endif()
emma_add_plugin(nlopt_solver SOURCES nlopt_solver.cpp LIBRARIES ${EMMA_NLOPT_TARGET})
emma_install_plugin(nlopt_solver)
