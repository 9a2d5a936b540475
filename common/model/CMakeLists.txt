# TinyXML (v1, found in cmake/VdrDependencies.cmake) is the XML parser urdfdom
# itself is built on; the loader uses it only to give line numbers for
# malformed XML and for the elements it rejects.
add_library(vdr_model STATIC src/hand_description.cpp src/model.cpp src/package_path.cpp
                             src/urdf_loader.cpp)
target_include_directories(vdr_model PUBLIC include)
target_link_libraries(vdr_model PUBLIC Eigen3::Eigen PRIVATE vdr_yaml vdr_urdfdom ${VDR_TINYXML_LIBRARY})
