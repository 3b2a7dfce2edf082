#include "fix_lmpdem_peaks.h"

#include "lmpdem_util.h"

#include "error.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;

FixLmpdemPeaks::FixLmpdemPeaks(LAMMPS *_lmp, int narg, char **arg) :
    FixLmpdemWatch(_lmp, narg, arg, 7, "v_name drop floor")
{
  drop = utils::numeric(FLERR, arg[5], false, lmp);
  floor_ = utils::numeric(FLERR, arg[6], false, lmp);
  if (drop <= 0.0 || drop >= 1.0) error->all(FLERR, "fix lmpdem/peaks: drop must be in (0, 1)");
  if (floor_ < 0.0 || floor_ > 1.0) error->all(FLERR, "fix lmpdem/peaks: floor must be in [0, 1]");
  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  global_freq = nevery;
}

void FixLmpdemPeaks::end_of_step()
{
  const double v = std::fabs(watched());
  const auto step = static_cast<double>(update->ntimestep);
  if (v > peak) {
    peak = v;
    peak_step = step;
    armed = true;
  } else if (armed && v < (1.0 - drop) * peak) {
    falls.push_back(peak);
    fall_steps.push_back(peak_step);
    armed = false;
  }
  std::size_t gone = 0;    // falls rise: those below floor x M never count again
  while (gone < falls.size() && falls[gone] < floor_ * peak) ++gone;
  if (gone) {
    falls.erase(falls.begin(), falls.begin() + gone);
    fall_steps.erase(fall_steps.begin(), fall_steps.begin() + gone);
  }
}

double FixLmpdemPeaks::compute_scalar()
{
  return falls.empty() ? peak : falls.front();
}

double FixLmpdemPeaks::compute_vector(int i)
{
  switch (i) {
    case 0: return peak;
    case 1: return peak_step;
    case 2: return falls.empty() ? peak : falls.front();
    default: return falls.empty() ? peak_step : fall_steps.front();
  }
}

void FixLmpdemPeaks::write_restart(FILE *fp)
{
  // the count of falls first: restart() gets the record without its size
  std::vector<double> list = {static_cast<double>(falls.size()), peak, peak_step, armed ? 1.0 : 0.0};
  for (std::size_t k = 0; k < falls.size(); ++k) {
    list.push_back(falls[k]);
    list.push_back(fall_steps[k]);
  }
  LMPDEM::write_restart_values(lmp, fp, list.data(), static_cast<int>(list.size()));
}

void FixLmpdemPeaks::restart(char *buf)
{
  auto *list = reinterpret_cast<double *>(buf);
  const auto n = static_cast<std::size_t>(list[0]);
  peak = list[1];
  peak_step = list[2];
  armed = list[3] > 0.5;
  falls.assign(n, 0.0);
  fall_steps.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    falls[k] = list[4 + 2 * k];
    fall_steps[k] = list[5 + 2 * k];
  }
}
