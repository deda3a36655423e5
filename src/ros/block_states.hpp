// The blocks' state messages (zpetc/state, pmfbc/state, ddob/state for rostopic and rosbag), filled
// alike by the block nodelets and the fused chain from the block in force. Velocities in m/s.
#pragma once

#include <pmfbc_motion/DdobState.h>
#include <pmfbc_motion/PmfbcState.h>
#include <pmfbc_motion/ZpetcState.h>

#include <cstdint>

#include "pmfbc_motion/control/ddob_block.hpp"
#include "pmfbc_motion/control/feedback_block.hpp"
#include "pmfbc_motion/control/zpetc_block.hpp"

namespace pmfbc_motion {

ZpetcState::Ptr zpetcState(std::uint64_t cycle, std::uint32_t design_id, const ZpetcBlock& zpetc,
                           double reference_filtered);
PmfbcState::Ptr pmfbcState(std::uint64_t cycle, std::uint32_t design_id,
                           const FeedbackBlock& feedback, double reference_filtered,
                           double position, double control);
// `sample_time` turns the block's estimate [m per sample] into m/s.
DdobState::Ptr ddobState(std::uint64_t cycle, std::uint32_t design_id, const DdobBlock& ddob,
                         double control, double command, double sample_time);

}  // namespace pmfbc_motion
