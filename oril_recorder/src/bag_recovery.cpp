#include "oril_recorder/bag_recovery.h"

#include <oril_msgs/EpisodeEvent.h>
#include <rosbag/bag.h>
#include <roslz4/lz4s.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <vector>

#include "oril_recorder/episode_files.h"
#include "oril_recorder/header_prefix.h"
#include "oril_recorder/raw_message.h"

namespace oril_recorder {
namespace {

// Bag format 2.0 record op codes (http://wiki.ros.org/Bags/Format/2.0).
constexpr uint8_t kOpMessageData = 0x02;
constexpr uint8_t kOpChunk = 0x05;
constexpr uint8_t kOpConnection = 0x07;
constexpr char kVersionLine[] = "#ROSBAG V2.0\n";
constexpr char kCompressionNone[] = "none";
constexpr char kCompressionLz4[] = "lz4";
constexpr size_t kLengthBytes = 4;

using Fields = std::map<std::string, std::string>;

uint32_t ReadU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

// A record: header fields and the data section, both inside `buffer`.
struct Record {
  Fields fields;
  const uint8_t* data = nullptr;
  uint32_t data_size = 0;
  size_t end = 0;  // offset just past the record
};

// Parses "len name=value" fields; false when malformed.
bool ParseFields(const uint8_t* p, size_t size, Fields* fields) {
  size_t pos = 0;
  while (pos < size) {
    if (size - pos < kLengthBytes) return false;
    const uint32_t len = ReadU32(p + pos);
    pos += kLengthBytes;
    if (len > size - pos) return false;
    const std::string field(reinterpret_cast<const char*>(p + pos), len);
    pos += len;
    const size_t eq = field.find('=');
    if (eq == std::string::npos) return false;
    (*fields)[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return true;
}

// Reads the record at `offset`; false when it is truncated or malformed.
bool ReadRecord(const uint8_t* buffer, size_t size, size_t offset,
                Record* record) {
  if (offset + kLengthBytes > size) return false;
  const uint32_t header_len = ReadU32(buffer + offset);
  size_t pos = offset + kLengthBytes;
  if (header_len > size - pos) return false;
  record->fields.clear();
  if (!ParseFields(buffer + pos, header_len, &record->fields)) return false;
  pos += header_len;
  if (pos + kLengthBytes > size) return false;
  record->data_size = ReadU32(buffer + pos);
  pos += kLengthBytes;
  if (record->data_size > size - pos) return false;
  record->data = buffer + pos;
  record->end = pos + record->data_size;
  return record->fields.count("op") == 1 && record->fields["op"].size() == 1;
}

uint8_t Op(const Record& r) {
  return static_cast<uint8_t>(r.fields.at("op")[0]);
}

uint32_t FieldU32(const Fields& fields, const std::string& name) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != 4) return 0;
  return ReadU32(reinterpret_cast<const uint8_t*>(it->second.data()));
}

struct Connection {
  std::string topic;
  boost::shared_ptr<std::map<std::string, std::string>> header;
  std::shared_ptr<const MessageType> type;  // from the header, on first use
};

struct Recovered {
  uint32_t connection = 0;
  uint32_t sec = 0;
  uint32_t nsec = 0;
  std::vector<uint8_t> data;
};

// Collects connections and messages from the records of one chunk's data;
// returns the offset just past the last complete record.
size_t ParseChunkData(const uint8_t* data, size_t size,
                      std::map<uint32_t, Connection>* connections,
                      std::vector<Recovered>* messages) {
  size_t offset = 0;
  Record record;
  while (ReadRecord(data, size, offset, &record)) {
    const uint8_t op = Op(record);
    if (op == kOpConnection) {
      Connection c;
      c.topic = record.fields["topic"];
      c.header = boost::make_shared<std::map<std::string, std::string>>();
      if (!ParseFields(record.data, record.data_size, c.header.get())) break;
      (*connections)[FieldU32(record.fields, "conn")] = c;
    } else if (op == kOpMessageData) {
      const auto time_it = record.fields.find("time");
      if (time_it == record.fields.end() || time_it->second.size() != 8) break;
      const auto* t = reinterpret_cast<const uint8_t*>(time_it->second.data());
      Recovered m;
      m.connection = FieldU32(record.fields, "conn");
      m.sec = ReadU32(t);
      m.nsec = ReadU32(t + 4);
      m.data.assign(record.data, record.data + record.data_size);
      messages->push_back(std::move(m));
    }
    offset = record.end;
  }
  return offset;
}

std::vector<uint8_t> ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw RecoveryError("cannot read '" + path + "': " + std::strerror(errno));
  }
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in),
                              std::istreambuf_iterator<char>());
}

void AddEventFacts(const RawMessage& raw, EpisodeSummary* summary) {
  oril_msgs::EpisodeEvent event;
  ros::serialization::IStream stream(const_cast<uint8_t*>(raw.data.data()),
                                     static_cast<uint32_t>(raw.data.size()));
  try {
    ros::serialization::deserialize(stream, event);
  } catch (const std::exception&) {
    return;
  }
  if (summary->task.empty()) summary->task = event.task;
  if (summary->source.empty()) summary->source = event.source;
  const int64_t stamp = static_cast<int64_t>(event.header.stamp.toNSec());
  if (event.event == oril_msgs::EpisodeEvent::START) {
    summary->start_ns = stamp;
  } else {
    summary->end_ns = stamp;
    summary->outcome = event.outcome;
    if (!event.source.empty()) summary->source = event.source;
  }
}

}  // namespace

RecoveryReport RecoverActiveBag(const std::string& active_path,
                                const std::string& episode_topic) {
  const std::string dir = DirectoryOf(active_path);
  const std::string id = EpisodeIdOfBag(active_path);
  RecoveryReport report;
  report.active_path = active_path;
  try {
    report.bag_path = EpisodeBagPath(dir, id);
  } catch (const InvalidEpisodeId& e) {
    throw RecoveryError("'" + active_path + "': " + e.what());
  }
  if (std::filesystem::exists(report.bag_path)) {
    throw RecoveryError("cannot recover '" + active_path + "': '" +
                        report.bag_path + "' already exists");
  }

  const std::vector<uint8_t> file = ReadWholeFile(active_path);
  const size_t version_len = std::strlen(kVersionLine);
  if (file.size() < version_len ||
      std::memcmp(file.data(), kVersionLine, version_len) != 0) {
    throw RecoveryError("'" + active_path + "' is not a rosbag 2.0 file");
  }

  std::map<uint32_t, Connection> connections;
  std::vector<Recovered> messages;
  bool lz4 = false;
  size_t offset = version_len;
  Record record;
  std::vector<std::string> problems;
  while (offset < file.size()) {
    // A record cut short by the crash ends the usable part of the file.
    if (!ReadRecord(file.data(), file.size(), offset, &record)) break;
    if (Op(record) == kOpChunk) {
      const std::string compression = record.fields["compression"];
      const uint32_t size = FieldU32(record.fields, "size");
      if (record.data_size == 0 && size == 0) {
        // The open chunk: its header still holds the placeholder sizes
        // (0, 0) rosbag writes first; its data runs to the end of the file.
        const uint8_t* data = record.data;
        const size_t available = file.size() - record.end;
        if (compression == kCompressionNone) {
          const size_t used =
              ParseChunkData(data, available, &connections, &messages);
          report.bytes_lost += available - used;
        } else {
          report.bytes_lost += available;
        }
        offset = file.size();
        break;
      }
      if (compression == kCompressionNone) {
        ParseChunkData(record.data, record.data_size, &connections, &messages);
      } else if (compression == kCompressionLz4) {
        lz4 = true;
        std::vector<char> in(record.data, record.data + record.data_size);
        std::vector<uint8_t> out(size);
        unsigned int out_size = size;
        const int rc = roslz4_buffToBuffDecompress(
            in.data(), static_cast<unsigned int>(in.size()),
            reinterpret_cast<char*>(out.data()), &out_size);
        if (rc < 0) {
          problems.push_back("an lz4 chunk did not decompress; skipped");
          report.bytes_lost += record.data_size;
          offset = record.end;
          continue;
        }
        ParseChunkData(out.data(), out_size, &connections, &messages);
      } else {
        problems.push_back("chunk compression '" + compression +
                           "' is not supported; chunk skipped");
        report.bytes_lost += record.data_size;
        offset = record.end;
        continue;
      }
      ++report.chunks_intact;
    }
    offset = record.end;
  }
  if (offset < file.size()) report.bytes_lost += file.size() - offset;

  EpisodeSummary& summary = report.summary;
  const std::string summary_path = EpisodeSummaryPath(dir, id);
  if (std::filesystem::exists(summary_path)) {
    try {
      summary = ReadSummaryFile(summary_path);
    } catch (const SummaryError& e) {
      problems.push_back(std::string("provisional summary unreadable: ") +
                         e.what());
    }
  }
  summary.episode_id = id;
  summary.topics.clear();
  summary.end_ns = 0;
  summary.bag = id + ".bag";
  summary.compression = lz4 ? "lz4" : "none";

  const std::string tmp_path = report.bag_path + ".recovering";
  {
    rosbag::Bag out;
    try {
      out.open(tmp_path, rosbag::bagmode::Write);
      out.setCompression(lz4 ? rosbag::compression::LZ4
                             : rosbag::compression::Uncompressed);
      for (const Recovered& m : messages) {
        const auto c = connections.find(m.connection);
        if (c == connections.end()) continue;  // its record was lost
        RawMessage raw;
        if (!c->second.type) {
          const auto& header = *c->second.header;
          const auto field = [&header](const char* key) {
            const auto it = header.find(key);
            return it == header.end() ? std::string() : it->second;
          };
          c->second.type = MakeMessageType(field("type"), field("md5sum"),
                                           field("message_definition"));
        }
        raw.type = c->second.type;
        raw.data = m.data;
        raw.connection_header = c->second.header;
        const ros::Time time(m.sec, m.nsec);
        out.write(c->second.topic, time, raw, raw.connection_header);
        ++report.messages;

        MessageInfo info;
        info.topic = c->second.topic;
        info.datatype = raw.type->datatype;
        info.bytes = raw.data.size();
        info.receive_ns = static_cast<int64_t>(time.toNSec());
        if (raw.type->starts_with_header) {
          const auto prefix =
              ParseHeaderPrefix(raw.data.data(), raw.data.size());
          if (prefix) info.stamp_ns = prefix->stamp_ns;
        }
        summary.topics[info.topic].AddRecorded(info, MessageTimeNs(info, true));
        if (info.topic == episode_topic) AddEventFacts(raw, &summary);
      }
      out.close();
    } catch (const rosbag::BagException& e) {
      std::remove(tmp_path.c_str());
      throw RecoveryError("cannot write recovered bag '" + tmp_path +
                          "': " + e.what());
    }
  }
  if (std::rename(tmp_path.c_str(), report.bag_path.c_str()) != 0) {
    throw RecoveryError("cannot rename '" + tmp_path + "' to '" +
                        report.bag_path + "': " + std::strerror(errno));
  }

  summary.status = EpisodeStatus::kRecovered;
  summary.problems = problems;
  summary.problems.push_back(
      "recovered from '" +
      std::filesystem::path(active_path).filename().string() +
      "' after the recorder died: " + std::to_string(report.messages) +
      " messages from " + std::to_string(report.chunks_intact) +
      " closed chunks (and the complete records of an uncompressed open " +
      "chunk), " + std::to_string(report.bytes_lost) +
      " bytes at the end unreadable");
  if (summary.end_ns == 0) summary.problems.push_back("no END event");
  WriteSummaryFile(summary, summary_path);
  std::remove(active_path.c_str());
  return report;
}

}  // namespace oril_recorder
