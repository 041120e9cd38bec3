#include "figures/figures.h"

namespace granudrag::figures {

const std::vector<const pipeline::Stage*>& figure_stages() {
  static const std::vector<const pipeline::Stage*> stages = {
      &fig1_stage(),    &fig2_stage(),   &fig3_stage(),     &fig4_stage(),   &fig5_stage(),
      &fig6_stage(),    &fig7_stage(),   &fig8_stage(),     &fig9_stage(),   &figA1_stage(),
      &figlift_stage(), &figvt_stage(),  &figresid_stage(), &figfyd_stage(), &figchain_stage(),
      &movie_stage(),   &figbox_stage(), &figgap_stage()};
  return stages;
}

void register_figures() {
  for (const pipeline::Stage* s : figure_stages()) pipeline::register_stage(s);
}

}  // namespace granudrag::figures
