#include "oril_recorder/recorder_node.h"

#include <oril_msgs/EpisodeEvent.h>
#include <ros/callback_queue.h>

#include <stdexcept>
#include <utility>

#include "oril_recorder/bag_recovery.h"
#include "oril_recorder/episode_event_msg.h"
#include "oril_recorder/episode_files.h"
#include "oril_recorder/episode_summary.h"
#include "oril_recorder/header_prefix.h"
#include "oril_recorder/raw_message.h"

namespace oril_recorder {
namespace {

constexpr double kBytesPerMegabyte = 1024.0 * 1024.0;
constexpr double kNsPerSecond = 1e9;
constexpr double kDropWarnPeriodS = 2.0;
constexpr char kTfMessageType[] = "tf2_msgs/TFMessage";
// How often the writer wakes up to close episodes in post-roll [s].
constexpr double kWriterTickS = 0.05;
constexpr uint32_t kMinChunkSize = 1024;  // [bytes]

int64_t ToNs(double seconds) {
  return static_cast<int64_t>(seconds * kNsPerSecond);
}

int64_t WallNowNs() {
  return static_cast<int64_t>(ros::WallTime::now().toNSec());
}

}  // namespace

RecorderOptions LoadRecorderOptions(const ros::NodeHandle& pnh) {
  RecorderOptions o;
  if (!pnh.getParam("dir", o.dir) || o.dir.empty()) {
    throw std::invalid_argument("parameter " + pnh.resolveName("dir") +
                                " (recording directory) is required");
  }
  if (pnh.hasParam("topics") && !pnh.getParam("topics", o.topics)) {
    throw std::invalid_argument("parameter " + pnh.resolveName("topics") +
                                " must be a list of topic names");
  }
  pnh.param("episode_topic", o.episode_topic, o.episode_topic);
  pnh.param("lz4", o.lz4, o.lz4);
  int chunk = static_cast<int>(o.chunk_size);
  pnh.param("chunk_size", chunk, chunk);
  if (chunk < static_cast<int>(kMinChunkSize)) {
    throw std::invalid_argument("parameter " + pnh.resolveName("chunk_size") +
                                " must be >= 1024 [bytes], got " +
                                std::to_string(chunk));
  }
  o.chunk_size = static_cast<uint32_t>(chunk);
  pnh.param("subscriber_queue", o.subscriber_queue, o.subscriber_queue);
  double buffer_mb = static_cast<double>(o.buffer_bytes) / kBytesPerMegabyte;
  pnh.param("buffer_size", buffer_mb, buffer_mb);
  if (buffer_mb <= 0.0) {
    throw std::invalid_argument("parameter " + pnh.resolveName("buffer_size") +
                                " must be > 0 [MB]");
  }
  o.buffer_bytes = static_cast<uint64_t>(buffer_mb * kBytesPerMegabyte);
  pnh.param("preroll", o.preroll_s, o.preroll_s);
  pnh.param("postroll", o.postroll_s, o.postroll_s);
  if (o.preroll_s < 0.0 || o.postroll_s < 0.0) {
    throw std::invalid_argument("parameters " + pnh.resolveName("preroll") +
                                " and " + pnh.resolveName("postroll") +
                                " must be >= 0 [s]");
  }
  pnh.param("use_header_stamps", o.use_header_stamps, o.use_header_stamps);
  pnh.param("type_timeout", o.type_timeout_s, o.type_timeout_s);
  pnh.param("callback_threads", o.callback_threads, o.callback_threads);
  if (o.callback_threads < 1) o.callback_threads = 1;
  if (pnh.hasParam("robots") && !pnh.getParam("robots", o.robots)) {
    throw std::invalid_argument("parameter " + pnh.resolveName("robots") +
                                " must be a list of robot namespaces");
  }
  pnh.param("check_coverage", o.check_coverage, o.check_coverage);
  if (pnh.hasParam("coverage_exempt") &&
      !pnh.getParam("coverage_exempt", o.coverage_exempt)) {
    throw std::invalid_argument("parameter " +
                                pnh.resolveName("coverage_exempt") +
                                " must be a list of topics");
  }
  // ~topic_rates: a list of {topic: <name>, hz: <number>} (topic names hold
  // '/', which a parameter map key cannot).
  XmlRpc::XmlRpcValue rates;
  if (pnh.getParam("topic_rates", rates)) {
    const std::string name = pnh.resolveName("topic_rates");
    if (rates.getType() != XmlRpc::XmlRpcValue::TypeArray) {
      throw std::invalid_argument("parameter " + name +
                                  " must be a list of {topic, hz}");
    }
    for (int i = 0; i < rates.size(); ++i) {
      XmlRpc::XmlRpcValue& entry = rates[i];
      if (entry.getType() != XmlRpc::XmlRpcValue::TypeStruct ||
          !entry.hasMember("topic") || !entry.hasMember("hz") ||
          entry["topic"].getType() != XmlRpc::XmlRpcValue::TypeString) {
        throw std::invalid_argument("parameter " + name + "[" +
                                    std::to_string(i) +
                                    "] must be {topic: <name>, hz: <number>}");
      }
      XmlRpc::XmlRpcValue& hz = entry["hz"];
      const double value = hz.getType() == XmlRpc::XmlRpcValue::TypeInt
                               ? static_cast<double>(static_cast<int>(hz))
                               : static_cast<double>(hz);
      if (!(value > 0.0)) {
        throw std::invalid_argument("parameter " + name + "[" +
                                    std::to_string(i) + "]: hz must be > 0");
      }
      o.topic_rates_hz[static_cast<std::string>(entry["topic"])] = value;
    }
  }
  return o;
}

RecorderNode::RecorderNode(const RecorderOptions& options, ros::NodeHandle nh)
    : options_(options), nh_(std::move(nh)) {
  CheckWritableDirectory(options_.dir);
  if (!options_.robots.empty()) {
    std::vector<std::string> namespaces;
    for (const std::string& robot : options_.robots) {
      namespaces.push_back(nh_.resolveName(robot, /*remap=*/false));
    }
    try {
      router_ = std::make_unique<RobotRouter>(namespaces);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("parameter ~robots: " +
                                  std::string(e.what()));
    }
  }
  const size_t robots = router_ ? router_->size() : 1;
  // A topic as robot `i` names it (relative names in its namespace).
  const auto resolve = [this](size_t i, const std::string& topic) {
    return router_ ? ros::names::resolve(router_->Namespace(i), topic)
                   : nh_.resolveName(topic);
  };
  for (size_t i = 0; i < robots; ++i) {
    episode_topics_.push_back(resolve(i, options_.episode_topic));
  }
  RecoverLeftovers();

  BagSinkOptions sink_options;
  sink_options.dir = options_.dir;
  sink_options.lz4 = options_.lz4;
  sink_options.chunk_size = options_.chunk_size;
  const int64_t since = static_cast<int64_t>(ros::Time::now().toNSec());
  for (size_t i = 0; i < robots; ++i) {
    CutterOptions cutter_options;
    cutter_options.episode_topic = episode_topics_[i];
    cutter_options.use_header_stamps = options_.use_header_stamps;
    cutter_options.preroll_ns = ToNs(options_.preroll_s);
    cutter_options.preroll_wall_ns = ToNs(options_.preroll_s);
    cutter_options.postroll_wall_ns = ToNs(options_.postroll_s);
    cutter_options.compression = options_.lz4 ? "lz4" : "none";
    cutter_options.chunk_size = options_.chunk_size;
    cutter_options.recording_since_ns = since;
    cutter_options.expected_topics.push_back(episode_topics_[i]);
    for (const std::string& topic : options_.topics) {
      cutter_options.expected_topics.push_back(resolve(i, topic));
    }
    for (const auto& [topic, hz] : options_.topic_rates_hz) {
      cutter_options.topic_rates_hz[resolve(i, topic)] = hz;
    }
    for (const std::string& topic : options_.coverage_exempt) {
      cutter_options.coverage_exempt.insert(resolve(i, topic));
    }
    cutter_options.check_coverage = options_.check_coverage;
    std::string tag;
    if (router_) {
      cutter_options.robot = router_->Id(i);
      tag = "robot " + router_->Id(i) + ": ";
    }
    sinks_.push_back(std::make_unique<BagSink>(sink_options));
    cutters_.push_back(std::make_unique<EpisodeCutter>(
        cutter_options, sinks_.back().get(),
        [this, tag](LogLevel level, const std::string& text) {
          Log(level, tag + text);
        }));
  }
  // Latched: a source that connects late still sees the last one.
  acks_pub_ = ros::NodeHandle("~").advertise<oril_msgs::EpisodeEvent>(
      oril_episodes::kAcksTopic, 100, /*latch=*/true);
  writer_ = std::thread(&RecorderNode::WriterLoop, this);

  nh_.setCallbackQueue(&callback_queue_);
  std::set<std::string> subscribed;
  for (size_t i = 0; i < robots; ++i) {
    Route route;
    route.robot = static_cast<int>(i);
    route.episode = true;
    if (subscribed.insert(episode_topics_[i]).second) {
      Subscribe(episode_topics_[i], route);
    }
  }
  for (size_t i = 0; i < robots; ++i) {
    for (const std::string& topic : options_.topics) {
      const std::string resolved = resolve(i, topic);
      if (!subscribed.insert(resolved).second) continue;
      Route route;
      if (router_) {
        const auto robot = router_->RobotOfTopic(resolved);
        route.robot = robot ? static_cast<int>(*robot) : -1;
      } else {
        route.robot = 0;
      }
      Subscribe(resolved, route);
    }
  }
  started_ = ros::WallTime::now();
  topic_check_timer_ = nh_.createWallTimer(
      ros::WallDuration(std::max(options_.type_timeout_s, kWriterTickS)),
      &RecorderNode::CheckTopics, this, /*oneshot=*/true);
  spinner_ = std::make_unique<ros::AsyncSpinner>(options_.callback_threads,
                                                 &callback_queue_);
  spinner_->start();
  std::string cutting_at;
  for (const std::string& topic : episode_topics_) {
    cutting_at += (cutting_at.empty() ? "" : ", ") + topic;
  }
  ROS_INFO_STREAM("recording "
                  << subscribed.size() << " topics into '" << options_.dir
                  << "' (" << (options_.lz4 ? "lz4" : "uncompressed")
                  << ", chunks of " << options_.chunk_size
                  << " bytes), cutting at " << cutting_at
                  << (router_ ? " (one episode stream per robot)" : ""));
}

RecorderNode::~RecorderNode() { Shutdown("recorder shut down"); }

void RecorderNode::RecoverLeftovers() {
  for (const std::string& active : FindActiveBags(options_.dir)) {
    // A multi-robot recording: the provisional summary names the robot,
    // hence the episode topic whose events the bag holds.
    std::string episode_topic = episode_topics_.front();
    if (router_) {
      try {
        const EpisodeSummary provisional = ReadSummaryFile(
            EpisodeSummaryPath(options_.dir, EpisodeIdOfBag(active)));
        for (size_t i = 0; i < router_->size(); ++i) {
          if (router_->Id(i) == provisional.robot) {
            episode_topic = episode_topics_[i];
          }
        }
      } catch (const std::exception&) {
        // No readable summary: recovery reports what it finds.
      }
    }
    try {
      const RecoveryReport report = RecoverActiveBag(active, episode_topic);
      ROS_WARN_STREAM("recovered '"
                      << active << "' (left by a recorder that died) as '"
                      << report.bag_path << "': " << report.messages
                      << " messages from " << report.chunks_intact
                      << " closed chunks, " << report.bytes_lost
                      << " bytes lost; marked incomplete\n"
                      << FormatSummary(report.summary));
    } catch (const RecoveryError& e) {
      ROS_ERROR_STREAM("cannot recover leftover bag: " << e.what());
    }
  }
}

void RecorderNode::Subscribe(const std::string& topic, const Route& route) {
  ros::SubscribeOptions ops;
  ops.topic = topic;
  ops.queue_size = static_cast<uint32_t>(options_.subscriber_queue);
  ops.md5sum = ros::message_traits::md5sum<topic_tools::ShapeShifter>();
  ops.datatype = ros::message_traits::datatype<topic_tools::ShapeShifter>();
  ops.helper = boost::make_shared<ros::SubscriptionCallbackHelperT<
      const ros::MessageEvent<topic_tools::ShapeShifter const>&>>(
      [this, topic, route, types = std::make_shared<ConnectionTypes>()](
          const ros::MessageEvent<topic_tools::ShapeShifter const>& ev) {
        OnMessage(ev, topic, route, types.get());
      });
  ops.transport_hints = ros::TransportHints().tcpNoDelay();
  // One callback of this subscription at a time: its ConnectionTypes cache
  // relies on it (roscpp's default, stated).
  ops.allow_concurrent_callbacks = false;
  subscribers_.push_back(nh_.subscribe(ops));
}

// The cache then holds the only reference to a closed connection's header.
void RecorderNode::ForgetClosedConnections(ConnectionTypes* types) {
  for (auto it = types->begin(); it != types->end();) {
    if (it->second.header.use_count() == 1) {
      it = types->erase(it);
    } else {
      ++it;
    }
  }
}

void RecorderNode::OnMessage(
    const ros::MessageEvent<topic_tools::ShapeShifter const>& ev,
    const std::string& topic, const Route& route, ConnectionTypes* types) {
  const auto& msg = ev.getConstMessage();
  auto raw = std::make_shared<RawMessage>();
  raw->connection_header = ev.getConnectionHeaderPtr();
  if (raw->connection_header) {
    auto& known = (*types)[raw->connection_header.get()];
    if (!known.type) {
      ForgetClosedConnections(types);
      known = {raw->connection_header,
               MakeMessageType(msg->getDataType(), msg->getMD5Sum(),
                               msg->getMessageDefinition())};
    }
    raw->type = known.type;
  } else {
    // roscpp gives every connection a header, intraprocess ones included;
    // should one come without, make the one rosbag needs.
    raw->type = MakeMessageType(msg->getDataType(), msg->getMD5Sum(),
                                msg->getMessageDefinition());
    raw->connection_header =
        boost::make_shared<std::map<std::string, std::string>>();
    (*raw->connection_header)["type"] = raw->type->datatype;
    (*raw->connection_header)["md5sum"] = raw->type->md5sum;
    (*raw->connection_header)["message_definition"] = raw->type->definition;
  }
  raw->data.resize(msg->size());
  ros::serialization::OStream stream(raw->data.data(),
                                     static_cast<uint32_t>(raw->data.size()));
  msg->write(stream);

  Item item;
  MessageInfo& info = item.message.info;
  info.topic = topic;
  info.datatype = raw->type->datatype;
  info.publisher = ev.getPublisherName();
  info.receive_ns = static_cast<int64_t>(ev.getReceiptTime().toNSec());
  info.bytes = raw->data.size();
  const auto latching = raw->connection_header->find("latching");
  info.latched =
      latching != raw->connection_header->end() && latching->second == "1";
  if (raw->type->starts_with_header) {
    const auto prefix = ParseHeaderPrefix(raw->data.data(), raw->data.size());
    if (prefix) {
      // An EpisodeEvent's stamp travels in item.event; its MessageInfo keeps
      // the receive time, which is what tells a replayed, latched START
      // from a fresh one when the recording's start is not known yet.
      if (!route.episode) info.stamp_ns = prefix->stamp_ns;
      info.seq_missing_before =
          seq_tracker_.Observe(topic, info.publisher, prefix->seq);
    }
  } else if (raw->type->datatype == kTfMessageType) {
    // Cut tf by its transforms' stamp, like every stamped topic.
    const auto stamp = ParseTfMessageStamp(raw->data.data(), raw->data.size());
    if (stamp) info.stamp_ns = *stamp;
  }
  if (info.seq_missing_before > 0) {
    ROS_WARN_STREAM_THROTTLE(
        kDropWarnPeriodS, topic << ": header.seq jumped, "
                                << info.seq_missing_before << " messages from "
                                << info.publisher
                                << " never reached the recorder");
  }
  if (route.robot >= 0) {
    item.cutters.push_back(static_cast<size_t>(route.robot));
  } else if (raw->type->datatype == kTfMessageType) {
    // Shared /tf, /tf_static: the robot whose prefix the frames carry;
    // frames of no robot (a common world) go to every robot.
    const auto frames = ParseTfChildFrames(raw->data.data(), raw->data.size());
    if (frames) item.cutters = router_->RobotsOfFrames(*frames);
    if (item.cutters.size() > 1) {
      ROS_WARN_STREAM_THROTTLE(
          kDropWarnPeriodS,
          topic << ": a message from " << info.publisher
                << " holds frames of several robots; it is recorded into "
                << "each of their episodes (publish one robot's frames per "
                << "message to keep the bags apart)");
    }
  }
  item.message.payload = raw;

  if (route.episode) {
    const auto event = msg->instantiate<oril_msgs::EpisodeEvent>();
    if (!event) {
      ROS_ERROR_STREAM_THROTTLE(kDropWarnPeriodS,
                                topic << " carries " << raw->type->datatype
                                      << ", not oril_msgs/EpisodeEvent: "
                                      << "ignored");
      return;
    }
    item.kind = Item::kEvent;
    item.event.start = event->event == oril_msgs::EpisodeEvent::START;
    item.event.episode_id = event->episode_id;
    item.event.task = event->task;
    item.event.source = event->source;
    item.event.outcome = event->outcome;
    item.event.stamp_ns =
        event->header.stamp.isZero()
            ? info.receive_ns
            : static_cast<int64_t>(event->header.stamp.toNSec());
    if (event->event != oril_msgs::EpisodeEvent::START &&
        event->event != oril_msgs::EpisodeEvent::END) {
      ROS_ERROR_STREAM(topic << ": event " << static_cast<int>(event->event)
                             << " is neither START nor END: ignored");
      return;
    }
    Push(std::move(item), /*droppable=*/false);
  } else {
    Push(std::move(item), /*droppable=*/true);
  }
}

void RecorderNode::Push(Item item, bool droppable) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    seen_topics_.insert(item.message.info.topic);
    if (stopping_) return;
    const uint64_t bytes = item.message.info.bytes;
    if (droppable && queued_bytes_ + bytes > options_.buffer_bytes) {
      // Queue full: drop this message, keep a record of the loss.
      const uint64_t total = ++dropped_total_[item.message.info.topic];
      ROS_WARN_STREAM_THROTTLE(
          kDropWarnPeriodS, "write queue full ("
                                << options_.buffer_bytes << " bytes): dropped "
                                << item.message.info.topic << " message, "
                                << total << " so far");
      item.kind = Item::kDrop;
      item.message.payload.reset();
      item.message.info.bytes = 0;
    } else {
      queued_bytes_ += bytes;
    }
    queue_.push_back(std::move(item));
  }
  cv_.notify_one();
}

void RecorderNode::WriterLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    cv_.wait_for(lock, std::chrono::duration<double>(kWriterTickS),
                 [this] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) {
      if (stopping_) return;
      lock.unlock();
      const int64_t now = WallNowNs();
      for (auto& cutter : cutters_) cutter->Tick(now);
      lock.lock();
      continue;
    }
    Item item = std::move(queue_.front());
    queue_.pop_front();
    queued_bytes_ -= item.message.info.bytes;
    lock.unlock();
    const int64_t now = WallNowNs();
    const auto deliver = [&](EpisodeCutter* cutter) {
      switch (item.kind) {
        case Item::kEvent:
          cutter->OnEvent(item.event, item.message, now);
          break;
        case Item::kMessage:
          cutter->OnMessage(item.message, now);
          break;
        case Item::kDrop:
          cutter->OnDropped(item.message.info);
          break;
      }
    };
    if (item.cutters.empty()) {
      for (auto& cutter : cutters_) deliver(cutter.get());
    } else {
      for (const size_t i : item.cutters) deliver(cutters_.at(i).get());
    }
    if (item.kind == Item::kEvent) {
      acks_pub_.publish(ToEpisodeEventMsg(item.event));
    }
    lock.lock();
  }
}

void RecorderNode::CheckTopics(const ros::WallTimerEvent&) {
  std::vector<std::string> silent;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const ros::Subscriber& sub : subscribers_) {
      const std::string topic = sub.getTopic();
      if (seen_topics_.count(topic) == 0 && sub.getNumPublishers() == 0) {
        silent.push_back(topic);
      }
    }
  }
  for (const std::string& topic : silent) {
    ROS_WARN_STREAM("topic " << topic << ": no publisher after "
                             << options_.type_timeout_s
                             << " s, its type is unresolved; nothing is "
                             << "recorded from it until one appears");
  }
}

void RecorderNode::Log(LogLevel level, const std::string& text) {
  switch (level) {
    case LogLevel::kInfo:
      ROS_INFO_STREAM(text);
      break;
    case LogLevel::kWarn:
      ROS_WARN_STREAM(text);
      break;
    case LogLevel::kError:
      ROS_ERROR_STREAM(text);
      break;
  }
}

void RecorderNode::Shutdown(const std::string& reason) {
  if (shut_down_) return;
  shut_down_ = true;
  if (spinner_) spinner_->stop();
  for (ros::Subscriber& sub : subscribers_) sub.shutdown();
  topic_check_timer_.stop();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_one();
  if (writer_.joinable()) writer_.join();  // drains the queue first
  for (auto& cutter : cutters_) cutter->Shutdown(reason);
}

}  // namespace oril_recorder
