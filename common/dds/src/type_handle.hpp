#pragma once
// What WriterBase and ReaderBase need of a type: its registered name and a
// factory of its Fast DDS type support. Shared by dds.cpp (the generated
// types) and raw.cpp (their serialized payloads).

#include <vdr/dds/dds.hpp>

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <string>

namespace vdr::dds::detail {

struct TypeHandle {
  std::string name;
  eprosima::fastdds::dds::TopicDataType* (*make)();
};

}  // namespace vdr::dds::detail
