#include "gallery_page.hpp"

#include <cstdio>

namespace kinvis::app {

namespace {

std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", x);
  return buffer;
}

std::string expectWord(GalleryExpect e) {
  return e == GalleryExpect::Higher ? "higher" : e == GalleryExpect::Lower ? "lower" : "none";
}

/// A metric of one half as text, "-" where the half has no particles or no such number.
std::string cell(const nlohmann::json& half, const std::string& key) {
  return half.is_object() && half.contains(key) ? number(half[key].get<double>()) : "-";
}

std::string escapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string checkText(const GalleryResult& r) {
  if (!r.checked) return "shown, not checked: no with/without metric applies";
  return std::string(r.held ? "held: " : "FAILED: ") + r.verdict;
}

}  // namespace

void checkGalleryResult(GalleryResult& r) {
  const GalleryClip& clip = *r.clip;
  r.checked = !clip.metric.empty() && clip.expect != GalleryExpect::None;
  r.held = true;
  if (!r.checked) return;
  const double without = r.left.at(clip.metric).get<double>();
  const double with = r.right.at(clip.metric).get<double>();
  const bool higher = clip.expect == GalleryExpect::Higher;
  r.held = higher ? with >= without + clip.margin : with <= without - clip.margin;
  r.verdict = clip.metric + " " + number(with) + " (with) " + (higher ? ">" : "<") + " " +
              number(without) + " (without) " + (higher ? "+ " : "- ") + number(clip.margin) +
              (r.held ? "" : " does not hold");
}

nlohmann::json galleryMetricsJson(const std::vector<GalleryResult>& results,
                                  const GalleryRun& run) {
  nlohmann::json j;
  j["command"] = run.command;
  j["date"] = run.date;
  j["settings"] = run.settings;
  j["seconds"] = run.seconds;
  nlohmann::json clips = nlohmann::json::array();
  bool all = true;
  for (const GalleryResult& r : results) {
    nlohmann::json c;
    c["name"] = r.clip->name;
    c["caption"] = r.clip->caption;
    c["about"] = r.clip->about;
    c["checked"] = r.checked;
    c["metric"] = r.clip->metric;
    c["expect"] = expectWord(r.clip->expect);
    c["margin"] = r.clip->margin;
    c["held"] = r.held;
    c["verdict"] = r.verdict;
    c["without"] = {{"label", r.clip->left.label}, {"command", r.leftCommand}, {"metrics", r.left}};
    c["with"] = {{"label", r.clip->right.label}, {"command", r.rightCommand}, {"metrics", r.right}};
    clips.push_back(c);
    all = all && r.held;
  }
  j["clips"] = clips;
  j["all_held"] = all;
  j["missing"] = galleryMissingClips();
  return j;
}

std::string galleryHtml(const std::vector<GalleryResult>& results, const GalleryRun& run) {
  std::string h =
      "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
      "<title>kinvis gallery</title>\n<style>\n"
      "body{font:15px/1.45 sans-serif;max-width:1040px;margin:2em auto;padding:0 1em;"
      "background:#16171b;color:#ddd}\na{color:#9cf}\nvideo{width:100%;background:#000}\n"
      "table{border-collapse:collapse;margin:.5em 0}\ntd,th{border:1px solid #444;padding:2px 8px;"
      "text-align:right}\nth:first-child,td:first-child{text-align:left}\n"
      ".held{color:#8d8}.failed{color:#f76}.note{color:#aaa}code{font-size:12px;color:#ccc}\n"
      "</style></head><body>\n<h1>kinvis gallery</h1>\n"
      "<p>The demonstration clips of Lum, Stompel and Ma (IEEE TVCG 2003, Sec. VI), each left "
      "<em>without</em> and right <em>with</em> the rule or cue. The numbers come from the same "
      "run: each half's own simulation, measured at the end of the clip.</p>\n"
      "<p class=\"note\">" +
      escapeHtml(run.command) + " &mdash; " + escapeHtml(run.date) + ", " + number(run.seconds) +
      " s</p>\n";
  for (const GalleryResult& r : results) {
    const GalleryClip& c = *r.clip;
    h += "<section id=\"" + c.name + "\">\n<h2>" + c.name + "</h2>\n<p>" + escapeHtml(c.caption) +
         "</p>\n<video src=\"" + c.name +
         ".mp4\" autoplay loop muted playsinline controls></video>\n"
         "<p><a href=\"" +
         c.name + ".mp4\">" + c.name + ".mp4</a> &middot; <a href=\"" + c.name + ".gif\">" +
         c.name + ".gif</a></p>\n<p>" + escapeHtml(c.about) +
         "</p>\n"
         "<table><tr><th>metric</th><th>" +
         escapeHtml(c.left.label) + "</th><th>" + escapeHtml(c.right.label) + "</th></tr>\n";
    for (const auto& [key, label] : galleryMetricLabels())
      h += "<tr><td>" + key + (key == c.metric ? " (checked)" : "") + "</td><td>" +
           cell(r.left, key) + "</td><td>" + cell(r.right, key) + "</td></tr>\n";
    h += "</table>\n<p class=\"" + std::string(r.checked ? (r.held ? "held" : "failed") : "note") +
         "\">" + escapeHtml(checkText(r)) + "</p>\n<p><code>" + escapeHtml(r.leftCommand) +
         "</code><br><code>" + escapeHtml(r.rightCommand) + "</code></p>\n</section>\n";
  }
  if (!galleryMissingClips().empty()) {
    h += "<h2>Not yet in the gallery</h2>\n<ul>\n";
    for (const std::string& m : galleryMissingClips()) h += "<li>" + escapeHtml(m) + "</li>\n";
    h += "</ul>\n";
  }
  return h + "</body></html>\n";
}

std::string galleryMarkdown(const std::vector<GalleryResult>& results, const GalleryRun& run) {
  std::string m =
      "# kinvis gallery\n\nThe demonstration clips of the paper (Sec. VI), each left *without* "
      "and right *with* the rule or cue; the numbers under each half come from its own "
      "simulation at the end of the clip (the metrics of `kinvis simulate --metrics`).\n\n"
      "Made by `" +
      run.command + "` on " + run.date + " in " + number(run.seconds) + " s.\n";
  for (const GalleryResult& r : results) {
    const GalleryClip& c = *r.clip;
    m += "\n## " + c.name + "\n\n" + c.caption + "\n\n![" + c.name + "](" + c.name + ".gif)\n\n[" +
         c.name + ".mp4](" + c.name + ".mp4). " + c.about + "\n\n| metric | " + c.left.label +
         " | " + c.right.label + " |\n|---|---:|---:|\n";
    for (const auto& [key, label] : galleryMetricLabels())
      m += "| " + key + (key == c.metric ? " (checked)" : "") + " | " + cell(r.left, key) + " | " +
           cell(r.right, key) + " |\n";
    m += "\n" + checkText(r) + ".\n";
  }
  if (!galleryMissingClips().empty()) m += "\n## Not yet in the gallery\n\n";
  for (const std::string& s : galleryMissingClips()) m += "- " + s + ".\n";
  return m;
}

}  // namespace kinvis::app
