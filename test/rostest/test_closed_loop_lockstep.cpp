// rostest: the per-axis controller nodelets of the paper's X and Y axes in closed loop, in
// lockstep, with this node as the cycle master, reference source and (linear, true 5th-order)
// plant.
//   1. every command and position equals, sample for sample (1e-9), the core library's simulation
//      of the same loop: the ROS wiring adds no delay, loss or reordering;
//   2. changing alpha at run time (dynamic_reconfigure) switches all six blocks at the design's
//      switch cycle, the command stays continuous, and the samples still equal the simulation;
//   3. selecting another case switches every block at one cycle;
//   4. a design that fails (alpha so large the loop is unstable) is rejected and the old one runs.
// With ~blocks: [chain] (closed_loop_lockstep_fused.test) the same for the fused chain nodelets,
// which publish the same per-block state topics; their design answers come from chain/design_ack.
// The references run cycles further ahead (~reference_lead, 4 in the .test), as the trajectory
// generator's do: the chain, or the PMFBC block behind the ZPETC, must hold them until their cycle.
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/DdobState.h>
#include <pmfbc_motion/DesignAck.h>
#include <pmfbc_motion/PmfbcState.h>
#include <pmfbc_motion/ReserveSwitch.h>
#include <pmfbc_motion/SelectCase.h>
#include <pmfbc_motion/ZpetcState.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <map>

#include <set>
#include "spin_until.hpp"

#include "../../src/ros/design_conversion.hpp"
#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/plant/linear_axis.hpp"

namespace pmfbc_motion {
namespace {

constexpr std::array<const char*, 2> kAxes = {"x", "y"};
constexpr std::array<const char*, 3> kBlocks = {"zpetc", "pmfbc", "ddob"};

// The reference r(k) of both axes: a 10 mm circle entered from rest.
double reference(std::size_t axis, std::uint64_t k) {
  const double t = 1e-3 * static_cast<double>(k);
  const double t0 = 0.1;
  const double theta = 2.0 * M_PI * (t - t0 * (1.0 - std::exp(-t / t0)));
  return axis == 0 ? 0.01 * (1.0 - std::cos(theta)) : 0.01 * std::sin(theta);
}

class LockstepCell {
 public:
  LockstepCell()
      : machine_(
            loadMachineConfig(std::string(PMFBC_SOURCE_DIR) + "/config/dyna1007.yaml").machine) {
    for (std::size_t i = 0; i < kAxes.size(); ++i) {
      const std::string ns = std::string("/cell/") + kAxes[i];
      plants_.emplace_back(machine_.plants[i]);
      feedback_pub_[i] = nh_.advertise<AxisFeedback>(ns + "/feedback", 100);
      reference_pub_[i] = nh_.advertise<AxisReference>(ns + "/reference", 100);
      subs_.push_back(nh_.subscribe<AxisCommand>(ns + "/command", 100,
                                                 [this, i](const AxisCommand::ConstPtr& m) {
                                                   if (m->cycle == cycle_) {
                                                     command_[i] = m->velocity;
                                                     have_command_[i] = true;
                                                   }
                                                 }));
      subs_.push_back(nh_.subscribe<ZpetcState>(
          ns + "/zpetc/state", 1000,
          [this, i](const ZpetcState::ConstPtr& m) { state_ids_[i][0][m->cycle] = m->design_id; }));
      subs_.push_back(nh_.subscribe<PmfbcState>(
          ns + "/pmfbc/state", 1000,
          [this, i](const PmfbcState::ConstPtr& m) { state_ids_[i][1][m->cycle] = m->design_id; }));
      subs_.push_back(nh_.subscribe<DdobState>(
          ns + "/ddob/state", 1000,
          [this, i](const DdobState::ConstPtr& m) { state_ids_[i][2][m->cycle] = m->design_id; }));
    }
    subs_.push_back(nh_.subscribe<CellDesignCoefficients>(
        "/cell/design", 10,
        [this](const CellDesignCoefficients::ConstPtr& m) { designs_[m->design_id] = *m; }));
    // As the bridge does, the switch cycle of each new design (ReserveSwitch): on a thread of its
    // own, since this cycle master stands still in the designer's service it calls meanwhile
    // (this cycle master holds every switch cycle until every block has the design anyway).
    ros::NodeHandle reserve_nh;
    reserve_nh.setCallbackQueue(&reserve_queue_);
    reserve_srv_ = reserve_nh.advertiseService<ReserveSwitch::Request, ReserveSwitch::Response>(
        "/cell/reserve_switch", [this](ReserveSwitch::Request& req, ReserveSwitch::Response& res) {
          res.switch_cycle = running_cycle_.load() + req.lead;
          return true;
        });
    reserve_spinner_.start();
    ros::NodeHandle("~").param("blocks", ack_blocks_, {"zpetc", "pmfbc", "ddob"});
    int lead = 0;
    ros::NodeHandle("~").param("reference_lead", lead, 0);
    reference_lead_ = static_cast<std::uint64_t>(std::max(lead, 0));
    for (const char* axis : kAxes) {
      for (const std::string& block : ack_blocks_) {
        subs_.push_back(
            nh_.subscribe<DesignAck>(std::string("/cell/") + axis + "/" + block + "/design_ack", 10,
                                     [this](const DesignAck::ConstPtr& m) {
                                       if (m->accepted)
                                         acks_[m->design_id].insert(m->axis + "/" + m->block);
                                     }));
      }
    }
  }

  // Spins until `done` or the timeout; false on timeout.
  template <typename Done>
  bool spinUntil(Done done, double timeout = 10.0) {
    return test::spinUntil(done, timeout);
  }

  // What is still missing, for the failure message.
  std::string missing() {
    std::string m;
    for (std::size_t i = 0; i < kAxes.size(); ++i)
      m += std::string(kAxes[i]) + ": feedback subscribers " +
           std::to_string(feedback_pub_[i].getNumSubscribers()) + ", reference subscribers " +
           std::to_string(reference_pub_[i].getNumSubscribers()) + "; ";
    m += "designs " + std::to_string(designs_.size());
    if (!designs_.empty())
      m += ", acks of the last " + std::to_string(acks_[designs_.rbegin()->first].size());
    for (const ros::Subscriber& s : subs_)
      if (s.getNumPublishers() < 1) m += "; no publisher on " + s.getTopic();
    return m;
  }

  bool waitReady() {
    return spinUntil(
        [this] {
          for (std::size_t i = 0; i < kAxes.size(); ++i)
            if (feedback_pub_[i].getNumSubscribers() < 1 ||
                reference_pub_[i].getNumSubscribers() < 1)
              return false;
          return !designs_.empty() && acks_[designs_.rbegin()->first].size() == acksExpected() &&
                 command_sub_connected();
        },
        30.0);
  }

  // Runs cycles [cycle_, cycle_ + n) as the cycle master; false if a command does not come.
  bool run(std::uint64_t n) {
    const std::size_t preview = designs_.begin()->second.max_preview;
    for (std::uint64_t end = cycle_ + n; cycle_ < end; ++cycle_) {
      // Hold a design's switch cycle until every block has it.
      for (const auto& [id, d] : designs_) {
        if (d.switch_cycle <= cycle_ &&
            !spinUntil([&] { return acks_[id].size() == acksExpected(); }, 5.0)) {
          ADD_FAILURE() << "design " << id << " was not accepted by all " << acksExpected()
                        << " blocks";
          return false;
        }
      }
      have_command_ = {false, false};
      for (std::size_t i = 0; i < kAxes.size(); ++i) {
        // With ~reference_lead L the references run L cycles further ahead, as the trajectory
        // generator's do (its ~lead): r(k + P + L) goes out with feedback(k), r(P) .. r(P + L) at
        // 0.
        for (std::uint64_t c = cycle_ == 0 ? 0 : reference_lead_; c <= reference_lead_; ++c) {
          auto r = boost::make_shared<AxisReference>();
          r->cycle = cycle_ + preview + c;
          r->position = reference(i, cycle_ + preview + c);
          reference_pub_[i].publish(r);
        }
        auto f = boost::make_shared<AxisFeedback>();
        f->cycle = cycle_;
        f->position = plants_[i].position();
        f->velocity = plants_[i].velocityPerSample() / 1e-3;
        f->applied_command = commands_[i].empty() ? 0.0 : commands_[i].back();
        positions_[i].push_back(f->position);
        feedback_pub_[i].publish(f);
      }
      if (!spinUntil([this] { return have_command_[0] && have_command_[1]; }, 5.0)) {
        ADD_FAILURE() << "no command for cycle " << cycle_;
        return false;
      }
      for (std::size_t i = 0; i < kAxes.size(); ++i) {
        commands_[i].push_back(command_[i]);
        plants_[i].apply(command_[i] * 1e-3);
      }
      running_cycle_ = cycle_ + 1;
    }
    return true;
  }

  // The core library's simulation of the same loop, with the designs received, switching at their
  // switch cycles. Returns commands [m/s] per axis.
  std::array<std::vector<double>, 2> simulate() const {
    std::array<std::vector<double>, 2> out;
    const CellDesignCoefficients& first = designs_.begin()->second;
    const std::size_t preview = first.max_preview;
    for (std::size_t i = 0; i < kAxes.size(); ++i) {
      AxisController ctrl(fromMessage(*findAxis(first, kAxes[i]), first.sample_time), preview);
      ctrl.prime(reference(i, preview));
      LinearAxis plant(machine_.plants[i]);
      for (std::uint64_t k = 0; k < cycle_; ++k) {
        for (const auto& [id, d] : designs_) {
          if (id != first.design_id && d.switch_cycle == k) {
            AxisBlocks next =
                makeAxisBlocks(fromMessage(*findAxis(d, kAxes[i]), d.sample_time), preview);
            ctrl.adopt(next, d.blend_cycles);
          }
        }
        const double e =
            ctrl.step(reference(i, k + preview), plant.position(), plant.velocityPerSample());
        out[i].push_back(e / 1e-3);
        plant.apply(e);
      }
    }
    return out;
  }

  std::size_t acksExpected() const { return kAxes.size() * ack_blocks_.size(); }

  bool command_sub_connected() const {
    for (const ros::Subscriber& s : subs_)
      if (s.getTopic().find("/cell/design") == std::string::npos && s.getNumPublishers() < 1)
        return false;
    return true;
  }

  ros::NodeHandle nh_;
  MachineModel machine_;
  std::vector<LinearAxis> plants_;
  std::array<ros::Publisher, 2> feedback_pub_;
  std::array<ros::Publisher, 2> reference_pub_;
  std::vector<ros::Subscriber> subs_;
  std::uint64_t cycle_ = 0;
  std::atomic<std::uint64_t> running_cycle_{0};  // cycle_, for the reserve_switch thread
  ros::CallbackQueue reserve_queue_;
  ros::AsyncSpinner reserve_spinner_{1, &reserve_queue_};
  ros::ServiceServer reserve_srv_;
  std::array<double, 2> command_{};
  std::array<bool, 2> have_command_{};
  std::array<std::vector<double>, 2> commands_;
  std::array<std::vector<double>, 2> positions_;
  std::map<std::uint32_t, CellDesignCoefficients> designs_;
  std::map<std::uint32_t, std::set<std::string>> acks_;
  std::vector<std::string> ack_blocks_;  // the nodelets of an axis that answer designs
  std::uint64_t reference_lead_ = 0;
  // How far a separate ZPETC block computes ahead of the feedback (the chain waits for it).
  std::uint64_t zpetcLead() const {
    return std::count(ack_blocks_.begin(), ack_blocks_.end(), "zpetc") > 0 ? reference_lead_ : 0;
  }
  std::array<std::array<std::map<std::uint64_t, std::uint32_t>, 3>, 2> state_ids_;
};

void expectSameAsSimulation(const LockstepCell& cell) {
  const auto sim = cell.simulate();
  for (std::size_t i = 0; i < kAxes.size(); ++i) {
    ASSERT_EQ(sim[i].size(), cell.commands_[i].size());
    double worst = 0.0;
    for (std::size_t k = 0; k < sim[i].size(); ++k)
      worst = std::max(worst, std::abs(sim[i][k] - cell.commands_[i][k]));
    EXPECT_LT(worst, 1e-9) << "axis " << kAxes[i] << ": largest command difference [m/s]";
  }
}

// Every block of both axes shows `before` up to switch_cycle - 1 and `after` from switch_cycle.
void expectSwitchTogether(const LockstepCell& cell, std::uint32_t before, std::uint32_t after,
                          std::uint64_t switch_cycle) {
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t b = 0; b < 3; ++b) {
      const auto& ids = cell.state_ids_[i][b];
      SCOPED_TRACE(std::string(kAxes[i]) + "/" + kBlocks[b]);
      ASSERT_TRUE(ids.count(switch_cycle - 1) && ids.count(switch_cycle)) << "states missing";
      EXPECT_EQ(ids.at(switch_cycle - 1), before);
      EXPECT_EQ(ids.at(switch_cycle), after);
    }
  }
}

double maxStep(const std::vector<double>& x, std::size_t from, std::size_t to) {
  double m = 0.0;
  for (std::size_t k = from + 1; k < to; ++k) m = std::max(m, std::abs(x[k] - x[k - 1]));
  return m;
}

TEST(ClosedLoopLockstep, NodeletsEqualTheCoreSimulationAndSwitchTogether) {
  LockstepCell cell;
  ASSERT_TRUE(cell.waitReady()) << "the controller nodelets and the designer did not come up: "
                                << cell.missing();
  const std::uint32_t first = cell.designs_.rbegin()->first;
  EXPECT_EQ(cell.designs_.at(first).case_name, "vi");

  // 1. Sample for sample.
  ASSERT_TRUE(cell.run(2500));
  expectSameAsSimulation(cell);
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t b = 0; b < 3; ++b) {
      const auto& ids = cell.state_ids_[i][b];
      EXPECT_TRUE(cell.spinUntil([&] { return ids.size() >= 2500u; }, 5.0));
      EXPECT_EQ(std::distance(ids.begin(), ids.lower_bound(2500)), 2500)
          << "every cycle 0 .. 2499 computed";
      // The ZPETC block computes as the references come, up to their lead ahead; the others (and
      // the chain) only the cycles whose feedback came.
      const std::uint64_t ahead = b == 0 ? cell.zpetcLead() : 0;
      EXPECT_LE(ids.rbegin()->first, 2499u + ahead) << "a cycle computed before its inputs came";
    }
  }

  // 2. alpha at run time through dynamic_reconfigure.
  dynamic_reconfigure::Reconfigure rc;
  dynamic_reconfigure::DoubleParameter alpha;
  alpha.name = "alpha";
  alpha.value = 2.6e-5;
  rc.request.config.doubles.push_back(alpha);
  ASSERT_TRUE(ros::service::call("/cell/designer/set_parameters", rc));
  ASSERT_TRUE(cell.spinUntil([&] { return cell.designs_.rbegin()->first > first; }));
  const std::uint32_t second = cell.designs_.rbegin()->first;
  const std::uint64_t s2 = cell.designs_.at(second).switch_cycle;
  EXPECT_GT(s2, cell.cycle_) << "the switch is scheduled ahead of the running cycle";
  ASSERT_TRUE(cell.run(1500));
  EXPECT_EQ(cell.designs_.at(second).blend_cycles, 100u);
  expectSwitchTogether(cell, first, second, s2);
  expectSameAsSimulation(cell);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::vector<double>& e = cell.commands_[i];
    // Without the blend the 18 % gain change would step the command by ~0.01 m/s, 15 times a
    // normal cycle's change; blended over blend_cycles it stays within a few normal changes (1.1
    // to 1.6 here, depending on where on the circle the designer's switch cycle falls).
    EXPECT_LT(maxStep(e, s2 - 1, s2 + 150), 3.0 * maxStep(e, s2 - 200, s2))
        << "axis " << kAxes[i] << ": the command changes no faster across the switch";
  }

  // 3. Another case through the service.
  SelectCase sc;
  sc.request.case_name = "v";
  ASSERT_TRUE(ros::service::call("/cell/designer/select_case", sc));
  ASSERT_TRUE(sc.response.success) << sc.response.message;
  const std::uint32_t third = sc.response.design_id;
  ASSERT_TRUE(cell.spinUntil([&] { return cell.designs_.count(third) == 1; }));
  const std::uint64_t s3 = cell.designs_.at(third).switch_cycle;
  ASSERT_TRUE(cell.run(s3 + 300 - cell.cycle_));
  expectSwitchTogether(cell, second, third, s3);

  // 4. A design that fails leaves the old one running.
  rc.request.config.doubles[0].value = 0.5;
  ASSERT_TRUE(ros::service::call("/cell/designer/set_parameters", rc));
  double alpha_back = 0.0;
  for (const auto& d : rc.response.config.doubles)
    if (d.name == "alpha") alpha_back = d.value;
  EXPECT_DOUBLE_EQ(alpha_back, 2.2e-5)
      << "the parameters return to the design in force (case v's alpha)";
  // Out of its range (dynamic_reconfigure would clamp 0 to 1e-9 and design it):
  // refused, and back to the design in force too.
  for (const double wrong : {0.0, -2.0, 1e-30}) {
    rc.request.config.doubles[0].value = wrong;
    ASSERT_TRUE(ros::service::call("/cell/designer/set_parameters", rc));
    for (const auto& d : rc.response.config.doubles)
      if (d.name == "alpha") alpha_back = d.value;
    EXPECT_DOUBLE_EQ(alpha_back, 2.2e-5) << "alpha " << wrong << " taken";
  }
  ASSERT_TRUE(cell.run(300));
  EXPECT_EQ(cell.designs_.rbegin()->first, third) << "no design was published";
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t b = 0; b < 3; ++b) EXPECT_EQ(cell.state_ids_[i][b].rbegin()->second, third);
  sc.request.case_name = "viii";
  ASSERT_TRUE(ros::service::call("/cell/designer/select_case", sc));
  EXPECT_FALSE(sc.response.success);
  EXPECT_NE(sc.response.message.find("no case 'viii'"), std::string::npos) << sc.response.message;
  EXPECT_EQ(sc.response.design_id, third);
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_closed_loop_lockstep");
  return RUN_ALL_TESTS();
}
