# The services' IDL conversions: values round-trip between the generated types
# and the libraries' types, and a cycle in the steady state allocates nothing.
set(conversion_libs vdr_glove_conversions vdr_kinematics_conversions vdr_collision_conversions
                    vdr_force_conversions vdr_grasp_conversions)
vdr_add_unit_test(test_service_conversions SOURCES test_conversions.cpp conversion_inputs.cpp
                  LIBS ${conversion_libs})
# Its own binary: it replaces the global operator new to count allocations.
vdr_add_unit_test(test_service_conversions_no_allocation
                  SOURCES test_conversions_no_allocation.cpp conversion_inputs.cpp
                  LIBS ${conversion_libs} vdr_counting_new)
# The logic the services drive, out of their mains (docs/architecture.md, "The service skeleton").
vdr_add_unit_test(test_service_libraries SOURCES test_service_libraries.cpp conversion_inputs.cpp
                  LIBS ${conversion_libs} vdr_scene vdr_glove)
