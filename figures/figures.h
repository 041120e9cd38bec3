// The paper's figures as pipeline stages (one file per figure in figures/,
// all built on FigureStage, figures/figure_stage.h). register_figures() adds
// them to the pipeline's stage registry; the granudrag command calls it at
// start-up. docs/figures.md describes each figure.
#pragma once

#include "pipeline/stage.h"

namespace granudrag::figures {

const pipeline::Stage& fig1_stage();
const pipeline::Stage& fig2_stage();
const pipeline::Stage& fig3_stage();
const pipeline::Stage& fig4_stage();
const pipeline::Stage& fig5_stage();
const pipeline::Stage& fig6_stage();
const pipeline::Stage& fig7_stage();
const pipeline::Stage& fig8_stage();
const pipeline::Stage& fig9_stage();
const pipeline::Stage& figA1_stage();
// Beyond the paper's figures: what a reader looks for beside them.
const pipeline::Stage& figlift_stage();
const pipeline::Stage& figvt_stage();
const pipeline::Stage& figresid_stage();
const pipeline::Stage& figfyd_stage();
const pipeline::Stage& figchain_stage();
const pipeline::Stage& movie_stage();
// Beyond the paper's questions (configs/extensions.yaml, docs/extensions.md).
const pipeline::Stage& figbox_stage();
const pipeline::Stage& figgap_stage();

// Every figure stage, in figure order.
const std::vector<const pipeline::Stage*>& figure_stages();
void register_figures();

}  // namespace granudrag::figures
