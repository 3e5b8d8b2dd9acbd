#include "diagnosis/mechanism.h"

#include "scenarios/calibration_config.h"  // value_text
#include "scenarios/config_reader.h"       // join

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace furrow::diagnosis {

namespace {

// Index of the (a, b) pair in the material set's interaction list (file order), or -1.
int pair_index(const scenarios::MaterialSetSpec& set, const std::string& a, const std::string& b) {
  for (std::size_t k = 0; k < set.interactions.size(); ++k) {
    const auto& i = set.interactions[k];
    if ((i.a == a && i.b == b) || (i.a == b && i.b == a)) return static_cast<int>(k);
  }
  return -1;
}

std::string interaction_key(int index, const std::string& field) {
  return "interactions[" + std::to_string(index) + "]." + field;
}

}  // namespace

std::vector<Mechanism> standard_mechanisms(const scenarios::FurrowConfig& base) {
  std::vector<Mechanism> out;
  const auto& set = base.material_set;
  const std::string& clay = base.bin.particle_material;
  const int cc = pair_index(set, clay, clay);
  const int cs = pair_index(set, clay, base.opener.material);

  if (cs >= 0) {
    const double g = set.interactions[cs].surface_energy;
    out.push_back({"clay_steel_adhesion",
                   "clay–steel adhesion (JKR soil–tool)",
                   "surface energy clay–" + base.opener.material,
                   "J/m²",
                   g,
                   0.0,
                   20.0,
                   g + 0.5 * (15.0 - g),
                   "clay sticks to the opener: draft and its fluctuation rise, the soil pulls the "
                   "opener down (vertical force falls), depth changes little",
                   {{interaction_key(cs, "surface_energy_jm2"), true, 0.0, 1.0}},
                   {}});
    // One pair for tool and bin: the key moves the walls' adhesion as well, which the
    // signature and the fit then count as the opener's (measured: docs/diagnosis.md, the
    // ninth look). Said, not refused: the user's base is the model as they have it.
    if (base.bin.walls_material == base.opener.material)
      out.back().caveat = "the bin's walls are of the opener's material (bin.walls_material: " +
                          base.opener.material +
                          "), so this key glues the soil to the floor and end wall too, which "
                          "a field does not have: give the walls a material of their own";
  }
  if (cc >= 0) {
    const double g = set.interactions[cc].surface_energy;
    out.push_back({"clay_clay_cohesion",
                   "clay–clay cohesion (JKR)",
                   "surface energy clay–clay",
                   "J/m²",
                   g,
                   0.0,
                   20.0,
                   g + 0.5 * (20.0 - g),
                   "a stronger soil: draft and the upward soil force rise, the opener runs "
                   "shallower and compresses the spring more; ridges stand higher",
                   {{interaction_key(cc, "surface_energy_jm2"), true, 0.0, 1.0}},
                   {}});
    if (base.bonds && set.interactions[cc].bond) {
      const auto& b = *set.interactions[cc].bond;
      out.push_back(
          {"bond_strength",
           "aggregate bonding strength (Bonding V2)",
           "bond strength factor (normal and shear strength × k)",
           "1",
           1.0,
           0.25,
           4.0,
           2.5,
           "aggregates harder to break: draft and its fluctuation rise, the opener "
           "runs shallower; fewer bonds break",
           {{interaction_key(cc, "bond.normal_strength_pa"), true, 0.0, b.normal_strength},
            {interaction_key(cc, "bond.shear_strength_pa"), true, 0.0, b.shear_strength}},
           {}});
    }
    const double mu_r = set.interactions[cc].rolling_friction;
    out.push_back({"rolling_resistance",
                   "rolling resistance (particle shape)",
                   "rolling friction clay–clay",
                   "1",
                   mu_r,
                   0.0,
                   0.5,
                   mu_r + 0.5 * (0.5 - mu_r),
                   "grains resist rolling: a stiffer, more angular soil — draft rises a little, "
                   "steeper furrow walls, depth slightly shallower",
                   {{interaction_key(cc, "rolling_friction"), true, 0.0, 1.0}},
                   {}});
  }
  if (base.bonds) {
    // The pan's depth is the field's (a penetrometer finds it), not fitted: the base
    // scenario's bin.pan_depth_mm, which stays inert while the factor is 1.
    const double k = base.pan.strength_factor;
    const double k_hi = std::max(6.0, 2.0 * k);  // the range covers any base
    out.push_back({"plough_pan",
                   "a compacted layer (plough pan)",
                   "bond strength factor below " + scenarios::value_text(base.pan.depth * 1e3) +
                       " mm (bin.pan_depth_mm)",
                   "1",
                   k,
                   1.0,
                   k_hi,
                   k + 0.4 * (k_hi - k),
                   "a hard layer the tip must cut: the opener rides shallower and the spring "
                   "compresses more, draft and the upward soil force rise, the furrow floor is "
                   "flatter; the depth fluctuation falls when the tip rides on the pan",
                   {{"bin.pan_strength_factor", false, 0.0, 1.0}},
                   {}});
  }
  out.push_back({"linkage_friction",
                 "friction in the depth-control linkage",
                 "Coulomb friction torque at the lower link's frame pin",
                 "N·m",
                 base.model.linkage_friction.coulomb_torque,
                 0.0,
                 100.0,
                 30.0,
                 "the opener follows the soil less: the spring force no longer sets the depth "
                 "alone, so depth changes by the friction's share of the spring torque "
                 "(shallower when it enters from above), its fluctuation falls",
                 {{"planter.linkage_friction_nm", false, 0.0, 1.0}},
                 {}});
  const std::string datum = base.undulation.depth_from_crests ? "crests" : "local_surface";
  out.push_back({"surface_undulation",
                 "surface undulation of the field",
                 "undulation amplitude (crest to trough) at 150 mm wavelength",
                 "mm",
                 base.undulation.amplitude * 1e3,
                 0.0,
                 30.0,
                 10.0,
                 "the depth below the local surface varies along travel with it (the opener "
                 "cannot follow a 150 mm wave): the depth fluctuates more, the mean runs "
                 "shallower, the travel windows' depths and forces differ from each other",
                 {{"bin.undulation_amplitude_mm", false, 0.0, 1.0}},
                 {{"bin.undulation_wavelength_mm",
                   scenarios::value_text(base.undulation.wavelength * 1e3), "150"},
                  // Stated on the runs it matters to: they are new runs in a store whose
                  // undulation runs recorded depth from the crests (before 2026-12-25). The
                  // base's own datum either way, so probes and base measure alike; unset at
                  // base on a flat field, which does not read it.
                  {"bin.undulation_depth_from",
                   base.undulation.amplitude > 0.0 ? datum : std::string(), datum}}});
  out.push_back(
      {"speed_fluctuation",
       "a speed fluctuation of the tractor",
       "speed fluctuation amplitude at 5 Hz",
       "km/h",
       base.towing.fluctuation_amplitude * 3.6,
       0.0,
       2.5,
       1.5,
       "the opener surges: draft fluctuation rises with the speed's, the depth "
       "fluctuates more; means move little",
       {{"towing.fluctuation_kmh", false, 0.0, 1.0}},
       {{"towing.fluctuation_hz", scenarios::value_text(base.towing.fluctuation_frequency), "5"}}});
  return out;
}

Mechanism& find_mechanism(std::vector<Mechanism>& mech, const std::string& id,
                          const std::string& what) {
  const auto it =
      std::find_if(mech.begin(), mech.end(), [&](const Mechanism& m) { return m.id == id; });
  if (it != mech.end()) return *it;
  std::vector<std::string> ids;
  for (const Mechanism& m : mech) ids.push_back(m.id);
  throw std::invalid_argument(what + ": '" + id + "' is not in the registry (" +
                              scenarios::join(ids, ", ") + ")");
}

void set_probes(std::vector<Mechanism>& mech, const std::vector<std::string>& probes,
                const std::vector<std::string>& considered) {
  std::set<std::string> seen;
  for (const std::string& p : probes) {
    const std::string what = "--probe '" + p + "'";
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument(what + ": expected id=value (e.g. clay_steel_adhesion=14)");
    const std::string id = p.substr(0, eq), text = p.substr(eq + 1);
    Mechanism& m = find_mechanism(mech, id, what);
    if (!considered.empty() &&
        std::find(considered.begin(), considered.end(), id) == considered.end())
      throw std::invalid_argument(what + ": '" + id + "' is not among --mechanisms (" +
                                  scenarios::join(considered, ", ") +
                                  "), so it has no signature to probe");
    if (!seen.insert(id).second)
      throw std::invalid_argument(what + ": " + id + " is probed twice; give it once");
    const std::string unit = m.unit == "1" ? "" : " " + m.unit;  // a factor has no unit word
    std::string allowed = "; allowed: [";  // appended: "…" + std::string warns falsely in GCC 12
    allowed += scenarios::value_text(m.lo) + ", " + scenarios::value_text(m.hi) + "]" + unit +
               ", at least " + scenarios::value_text(1e-3 * (m.hi - m.lo)) + unit +
               " from the base value " + scenarios::value_text(m.base) + unit;
    // from_chars: the whole text, decimal only (no leading space, no hex, no "+").
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
      throw std::invalid_argument(what + ": '" + text + "' is not a number" + allowed);
    if (v < m.lo || v > m.hi)
      throw std::invalid_argument(what + ": " + text + unit + " is outside the plausible range" +
                                  allowed);
    // A signature is Δfeature / Δθ: a step far below the range would divide noise by nothing.
    if (std::abs(v - m.base) < 1e-3 * (m.hi - m.lo))
      throw std::invalid_argument(what + ": " + text + unit +
                                  " does not move the parameter far enough" + allowed);
    m.probe = v;
  }
}

double far_probe(const Mechanism& m) {
  const double edge = m.probe > m.base ? m.hi : m.lo;
  return m.probe + 0.5 * (edge - m.probe);
}

void mechanism_settings(const Mechanism& m, double theta, std::vector<std::string>& scenario,
                        std::vector<std::string>& material) {
  for (const MechanismKey& k : m.keys) {
    const std::string text = k.key + "=" + scenarios::value_text(k.offset + k.slope * theta);
    (k.material ? material : scenario).push_back(text);
  }
  for (const FixedKey& f : m.fixed)
    scenario.push_back(f.key + "=" + (theta == m.base ? f.base_value : f.active_value));
}

}  // namespace furrow::diagnosis
