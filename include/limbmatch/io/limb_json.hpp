// The limb file format (README "Limb files"): JSON in SI units.
//
//   { "thigh": { "length": 0.6,
//                "masses":   [ {"mass": 4.0, "position": 0.2}, ... ],
//                "segments": [ {"mass": 11.0, "com": 0.211, "inertia_proximal": 0.632} ],
//                "cones":    [ {"length": 0.51, "radius_proximal": 0.095,
//                               "radius_distal": 0.055, "density": 1062} ] },
//     "shank": { ... } }
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "limbmatch/io/json_input.hpp"
#include "limbmatch/model/anthropometry.hpp"
#include "limbmatch/model/cone_shape.hpp"
#include "limbmatch/model/limb.hpp"

namespace limbmatch {

// Reads and checks a limb object at `path` (every problem goes to `diag`):
// the JSON's shape here, the values by validate() (model/validate.hpp).
// `cones` (when given) receives each segment's cone (see read_link).
Limb parse_limb(const Json& j, const std::string& path, Diagnostics& diag,
                LimbCones* cones = nullptr);
Link parse_link(const Json& j, const std::string& path, Diagnostics& diag);
// Reads a link's JSON without checking its values, for a caller whose own
// validate() checks them (a design link's fixed parts); records in `diag`
// which JSON each derived segment came from (cones, inertia_proximal).
// Each part may say its "role" ("prosthesis", the default, or
// "residual_limb"); `mass_roles` and `segment_roles` (when given) receive
// them, segments from cones after the JSON segments as in the link.
// `segment_cones` (when given) receives per segment the cone it came from:
// a `cones` entry's shape, or a segment's own `"cone"` (the description
// limbmatch writes beside a segment made from a cone, read back as it is),
// else none.
Link read_link(const Json& j, const std::string& path, Diagnostics& diag,
               std::vector<PartRole>* mass_roles = nullptr,
               std::vector<PartRole>* segment_roles = nullptr,
               SegmentCones* segment_cones = nullptr);

// A design job's `reference`: a limb object as above, or an anthropometric
// preset (anthropometry.hpp). A preset may name an amputation level
// ({"anthropometry": {..., "amputation": {"level": 0.35}}}); it is checked
// and, when `amputation` is given, returned there (the design job adds the
// residual limb to its thigh). The reference itself is the healthy leg.
Limb parse_reference(const Json& j, const std::string& path, Diagnostics& diag,
                     std::optional<Amputation>* amputation = nullptr, LimbCones* cones = nullptr);

// Reads a whole limb document, or the `reference` limb of a design job
// document. Throws InputError naming `source` and every problem found.
Limb parse_limb_document(const Json& doc, const std::string& source);
// The same for a file (limbmatch coeffs, modes), naming the file.
Limb load_limb_file(const std::string& filename);

// The limb as a limb-file object (segments written with inertia_com), a
// segment that came from a cone with its shape ("cone": {"start", "length",
// "radius_proximal", "radius_distal", "density"}).
Json limb_to_json(const Limb& limb, const LimbCones& cones = {});
Json link_to_json(const Link& link, const SegmentCones& cones = {});
// The same with each part's role; only residual_limb is written (parts past
// the lists' ends are prosthesis).
Json link_to_json(const Link& link, const std::vector<PartRole>& mass_roles,
                  const std::vector<PartRole>& segment_roles, const SegmentCones& cones = {});

}  // namespace limbmatch
