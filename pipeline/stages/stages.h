// Accessors of every stage defined in pipeline/stages/.
#pragma once

#include "pipeline/stage.h"

namespace granudrag::pipeline::stages {

const Stage& size_stage();
const Stage& pack_stage();
const Stage& equilibrate_stage();
const Stage& drag_stage();
const Stage& steady_stage();
const Stage& contacts_stage();
const Stage& frames_stage();
const Stage& yield_stage();
const Stage& stress_stage();
const Stage& fit_stage();

}  // namespace granudrag::pipeline::stages
