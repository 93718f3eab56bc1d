#include "limbmatch/dynamics/link_trig.hpp"

#include "link_trig_inline.hpp"

namespace limbmatch {

LinkTrig link_trig(const Vec2& q) { return detail::link_trig_inline(q); }

}  // namespace limbmatch
