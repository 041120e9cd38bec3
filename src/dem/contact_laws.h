// The contact laws the engine is compiled for, and the one switch that maps
// ContactParams::law to its struct. The engine instantiates its pair loops
// once per law of GRANUDRAG_CONTACT_LAWS (simulation_pairs.cpp,
// simulation_intruders.cpp) and picks one per run (Simulation::Impl::
// advance); the time-step bounds, collision times and restitutions of
// dem/params.h go through the same switch. A new law is a header like
// contact_law_hertz.h (with its kLaw, a new ContactLaw value), its name in
// the list below, and its kName among the choices of contact.law.
#pragma once

#include <utility>

#include "dem/contact_law.h"
#include "dem/contact_law_hertz.h"
#include "dem/params.h"

// X(Law) for every law, the default first.
#define GRANUDRAG_CONTACT_LAWS(X) X(LinearSpringDashpot) X(HertzMindlinTsuji)

namespace granudrag::dem {

// Calls f with the law of c (its struct, built by from(c)).
template <class F>
decltype(auto) with_contact_law(const ContactParams& c, F&& f) {
  switch (c.law) {
#define GRANUDRAG_LAW_CASE(Law) \
  case Law::kLaw:               \
    return std::forward<F>(f)(Law::from(c));
    GRANUDRAG_CONTACT_LAWS(GRANUDRAG_LAW_CASE)
#undef GRANUDRAG_LAW_CASE
  }
  return std::forward<F>(f)(LinearSpringDashpot::from(c));  // not reached: every value has a case
}

}  // namespace granudrag::dem
