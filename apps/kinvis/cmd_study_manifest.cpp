// study.json: what a generated study is (data sets with ground truth, conditions, framing,
// assignment), read by the page and by `kinvis study analyze`.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cmd_study.hpp"
#include "kinvis/core/error.hpp"

namespace kinvis::app {

namespace {

using nlohmann::json;

json datasetToJson(
    const StudyDataset& d, const std::vector<std::string>& conditions,
    const std::function<std::string(const std::string&, const std::string&)>& stimuli) {
  json bumps = json::array();
  for (const HeightfieldBump& b : d.info.bumps)
    bumps.push_back(
        {{"x", b.center.x()}, {"y", b.center.y()}, {"sigma", b.sigma}, {"height", b.height}});
  json files = json::object();
  for (const std::string& c : conditions) files[c] = stimuli(d.id, c);
  return {
      {"id", d.id},
      {"spec", d.spec},
      {"size", d.info.size},
      {"bumps", bumps},
      {"max",
       {{"x", d.max.at.x}, {"y", d.max.at.y}, {"z", d.max.z}, {"bump", d.info.tallestPeak()}}},
      {"min",
       {{"x", d.min.at.x}, {"y", d.min.at.y}, {"z", d.min.z}, {"bump", d.info.deepestValley()}}},
      {"peak_ratio", d.peakRatio},
      {"valley_ratio", d.valleyRatio},
      {"stimuli", files}};
}

// Typed access that names the field in the error.
struct Reader {
  const std::string& path;
  const json& at(const json& j, const std::string& key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) throw InputError(path, where + key, "missing field");
    return j.at(key);
  }
  double number(const json& j, const std::string& key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_number()) throw InputError(path, where + key, "expected a number");
    return v.get<double>();
  }
  std::string string(const json& j, const std::string& key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_string()) throw InputError(path, where + key, "expected a string");
    return v.get<std::string>();
  }
  const json& array(const json& j, const std::string& key, const std::string& where) const {
    const json& v = at(j, key, where);
    if (!v.is_array()) throw InputError(path, where + key, "expected an array");
    return v;
  }
};

StudyDataset datasetFromJson(const json& j, const Reader& r, const std::string& where) {
  StudyDataset d;
  d.id = r.string(j, "id", where);
  d.spec = r.string(j, "spec", where);
  d.info.size = float(r.number(j, "size", where));
  const json& bumps = r.array(j, "bumps", where);
  for (size_t k = 0; k < bumps.size(); ++k) {
    const std::string w = where + "bumps[" + std::to_string(k) + "].";
    d.info.bumps.push_back(
        {Vec2f(float(r.number(bumps[k], "x", w)), float(r.number(bumps[k], "y", w))),
         float(r.number(bumps[k], "sigma", w)), float(r.number(bumps[k], "height", w))});
  }
  if (d.info.bumps.size() < 2)
    throw InputError(r.path, where + "bumps", "expected at least a peak and a valley");
  for (const char* task : {"max", "min"}) {
    const json& e = r.at(j, task, where);
    const std::string w = where + task + ".";
    SurfaceExtremum& x = std::string(task) == "max" ? d.max : d.min;
    x.at = {r.number(e, "x", w), r.number(e, "y", w)};
    x.z = r.number(e, "z", w);
  }
  d.peakRatio = j.value("peak_ratio", 0.0);
  d.valleyRatio = j.value("valley_ratio", 0.0);
  return d;
}

}  // namespace

json manifestToJson(
    const StudyManifest& m,
    const std::function<std::string(const std::string&, const std::string&)>& stimuli) {
  const StudyFraming& f = m.framing;
  json datasets = json::array();
  for (const StudyDataset& d : m.datasets)
    datasets.push_back(datasetToJson(d, m.conditions, stimuli));
  json participants = json::array();
  for (size_t p = 0; p < m.assignment.participants.size(); ++p) {
    json trials = json::array();
    for (const AssignedTrial& t : m.assignment.participants[p])
      trials.push_back({{"dataset", m.datasets[size_t(t.dataset)].id},
                        {"condition", m.conditions[size_t(t.condition)]}});
    participants.push_back({{"number", p + 1}, {"trials", trials}});
  }
  return {
      {"format", "kinvis-study"},
      {"version", 1},
      {"seed", m.seed},
      {"seconds", m.seconds},
      {"task",
       {{"order", json::array({"max", "min"})},
        {"max", "Click the HIGHEST point of the surface: the one closest to you."},
        {"min", "Click the LOWEST point of the surface: the one farthest from you."}}},
      {"conditions", m.conditions},
      {"image", {{"width", f.width}, {"height", f.height}}},
      {"mapping",
       {{"projection", "orthographic"},
        {"view", "from straight above: looking down -z, image right = +x, image up = +y"},
        {"x_min", f.xMin},
        {"x_max", f.xMax},
        {"y_min", f.yMin},
        {"y_max", f.yMax},
        {"pixel_to_ground",
         "x = x_min + px / width * (x_max - x_min); y = y_max - py / height * (y_max - y_min); "
         "(px, py) in image pixels from the top-left corner, pixel (i, j) covers [i, i+1) x [j, "
         "j+1)"}}},
      {"heightfield",
       {{"peaks", m.datasetOptions.peaks},
        {"valleys", m.datasetOptions.valleys},
        {"height", m.datasetOptions.height},
        {"mesh_n", m.datasetOptions.meshN}}},
      {"scoring", m.scoring.text()},
      {"datasets", datasets},
      {"practice", datasetToJson(m.practice, m.conditions, stimuli)},
      {"participants", participants},
  };
}

StudyManifest manifestFromJson(const json& j, const std::string& path) {
  const Reader r{path};
  if (!j.is_object() || j.value("format", "") != "kinvis-study")
    throw InputError(path, "format",
                     "not a kinvis study manifest (expected \"format\": \"kinvis-study\")");
  StudyManifest m;
  m.seed = uint64_t(r.number(j, "seed", ""));
  m.seconds = r.number(j, "seconds", "");
  for (const json& c : r.array(j, "conditions", "")) {
    if (!c.is_string()) throw InputError(path, "conditions", "expected strings");
    m.conditions.push_back(c.get<std::string>());
  }
  if (m.conditions.empty()) throw InputError(path, "conditions", "expected at least one condition");
  const json& image = r.at(j, "image", "");
  m.framing.width = int(r.number(image, "width", "image."));
  m.framing.height = int(r.number(image, "height", "image."));
  const json& map = r.at(j, "mapping", "");
  if (r.string(map, "projection", "mapping.") != "orthographic")
    throw InputError(path, "mapping.projection", "expected \"orthographic\"");
  m.framing.xMin = r.number(map, "x_min", "mapping.");
  m.framing.xMax = r.number(map, "x_max", "mapping.");
  m.framing.yMin = r.number(map, "y_min", "mapping.");
  m.framing.yMax = r.number(map, "y_max", "mapping.");
  if (!(m.framing.width > 0 && m.framing.height > 0 && m.framing.xMax > m.framing.xMin &&
        m.framing.yMax > m.framing.yMin))
    throw InputError(path, "mapping",
                     "expected a positive image size and x_max > x_min, y_max > y_min");
  m.scoring = parseScoringRule(j.value("scoring", std::string("basin")), path + ": scoring");
  const json& datasets = r.array(j, "datasets", "");
  for (size_t k = 0; k < datasets.size(); ++k)
    m.datasets.push_back(datasetFromJson(datasets[k], r, "datasets[" + std::to_string(k) + "]."));
  if (j.contains("practice")) m.practice = datasetFromJson(j.at("practice"), r, "practice.");
  return m;
}

StudyManifest readManifest(const std::string& given) {
  std::filesystem::path path(given);
  if (std::filesystem::is_directory(path)) path /= kStudyManifestName;
  std::ifstream in(path);
  if (!in)
    throw InputError(path.string(), "", "cannot read the study manifest (expected DIR/study.json)");
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::parse_error& e) {
    throw InputError(path.string(), "byte " + std::to_string(e.byte), "not valid JSON");
  }
  return manifestFromJson(j, path.string());
}

}  // namespace kinvis::app
