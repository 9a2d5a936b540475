# Each subdirectory is one library, vdr_<name>, namespace vdr::<name>.
# Only dds/ includes Fast DDS.
vdr_add_subdirectories()
