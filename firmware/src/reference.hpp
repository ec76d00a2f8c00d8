// Host reference figures the image must reproduce.
//
// Obtained by running the same program on the host in double precision:
//   firmware/host_reference.sh        (x86-64, g++ 12.2 -O2, glibc libm)
// which prints "path length pre-designed" and "path length modified" with 17 significant digits
// (the last one may be off by one: far inside the tolerances). If the motion in demo.cpp
// changes, run it again and paste the new values. For the record, the host's float build
// (host_reference.sh float) gives 0.53260689973831176 and 0.55580061674118040: 1.6e-6 m and
// 1.8e-6 m from these.
#pragma once

namespace sidestep::firmware::reference {

// Tip path length (m) over t_k = k T / 1500, k = 0..1500, of the MELFA RV-1A paper_like motion.
inline constexpr double kPathPredesigned = 5.3260525838912648e-01;
inline constexpr double kPathModified = 5.5579885275733448e-01;

// Agreement required of the target: double (M7) to 1e-9 relative, float (M4F) to 1e-4 m.
inline constexpr double kRelativeToleranceDouble = 1e-9;
inline constexpr double kAbsoluteToleranceFloat = 1e-4;

}  // namespace sidestep::firmware::reference
