// The largest pulley radius a design's body is scaled to when nothing else says (ep export's
// and ep retune's --max-pulley-radius, a variations file's muscles.max_pulley_radius_mm): the
// one declaration, since the same radius fixes the pulley scale a, and so every built part's
// size, wherever a body is turned into parts.
#pragma once

namespace ep {

inline constexpr double kDefaultMaxPulleyRadiusM = 0.030;

}  // namespace ep
