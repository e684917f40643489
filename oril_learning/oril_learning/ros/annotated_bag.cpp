#include "oril_learning/ros/annotated_bag.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/Float32.h>

#include <filesystem>

#include "oril_learning/ros/bag_converter.h"

namespace oril_learning {

std::string WriteAnnotatedBag(const EpisodeAnnotation& annotation,
                              const std::string& output_dir) {
  const EpisodeRecord& episode = *annotation.episode;
  std::filesystem::create_directories(output_dir);
  const std::string output = output_dir + "/" + episode.id + ".bag";
  rosbag::Bag in;
  try {
    in.open(episode.bag, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& error) {
    throw BagConversionError(episode.bag, "",
                             std::string("unreadable: ") + error.what());
  }
  try {
    rosbag::Bag out(output, rosbag::bagmode::Write);
    rosbag::View view(in);
    for (const rosbag::MessageInstance& m : view) {
      out.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
    }
    for (size_t t = 0; t < annotation.reward.size(); ++t) {
      std_msgs::Float32 reward;
      reward.data = annotation.reward[t];
      ros::Time stamp;
      stamp.fromNSec(static_cast<uint64_t>(annotation.stamps[t]));
      out.write(std::string("/") + kRewardTopic, stamp, reward);
    }
    out.close();
  } catch (const rosbag::BagException& error) {
    throw std::runtime_error("cannot write annotated bag '" + output +
                             "': " + error.what());
  }
  return output;
}

}  // namespace oril_learning
