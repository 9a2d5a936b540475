vdr_add_unit_test(test_kinematics
  SOURCES test_forward_kinematics.cpp test_against_kdl.cpp
  LIBS vdr_kinematics vdr_kdl)
# Its own binary: it replaces the global operator new to count allocations.
vdr_add_unit_test(test_kinematics_no_allocation SOURCES test_no_allocation.cpp
                  LIBS vdr_kinematics vdr_counting_new)
