#include "render/pvd.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "render/atomic_file.hpp"

namespace undex::render {

namespace {

// Value of attribute `name` inside one XML start tag, or false if absent.
bool attribute(const std::string& tag, const std::string& name, std::string& value) {
  std::size_t pos = 0;
  while ((pos = tag.find(name, pos)) != std::string::npos) {
    const bool starts_word = pos > 0 && (tag[pos - 1] == ' ' || tag[pos - 1] == '\t' ||
                                         tag[pos - 1] == '\n' || tag[pos - 1] == '\r');
    std::size_t p = pos + name.size();
    while (p < tag.size() && (tag[p] == ' ' || tag[p] == '\t')) ++p;
    if (starts_word && p < tag.size() && tag[p] == '=') {
      ++p;
      while (p < tag.size() && (tag[p] == ' ' || tag[p] == '\t')) ++p;
      if (p >= tag.size() || (tag[p] != '"' && tag[p] != '\'')) return false;
      const char quote = tag[p];
      const std::size_t end = tag.find(quote, p + 1);
      if (end == std::string::npos) return false;
      value = tag.substr(p + 1, end - p - 1);
      return true;
    }
    pos += name.size();
  }
  return false;
}

std::string xmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string xmlUnescape(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '&') {
      static const std::pair<const char*, char> entities[] = {
          {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
      bool matched = false;
      for (const auto& [entity, c] : entities) {
        const std::string e(entity);
        if (text.compare(i, e.size(), e) == 0) {
          out += c;
          i += e.size() - 1;
          matched = true;
          break;
        }
      }
      if (matched) continue;
    }
    out += text[i];
  }
  return out;
}

}  // namespace

std::string pvdText(const std::vector<PvdEntry>& entries) {
  std::string text =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const PvdEntry& e : entries) {
    text += fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                        e.time_s, xmlEscape(e.file));
  }
  text += "  </Collection>\n</VTKFile>\n";
  return text;
}

std::vector<PvdEntry> readPvd(const std::filesystem::path& pvd_path) {
  std::ifstream in(pvd_path);
  if (!in) throw std::runtime_error("cannot read " + pvd_path.string());
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.find("Collection") == std::string::npos) {
    throw std::runtime_error(pvd_path.string() + " is not a VTK collection (.pvd) file");
  }
  std::vector<PvdEntry> entries;
  std::size_t pos = 0;
  while ((pos = text.find("<DataSet", pos)) != std::string::npos) {
    const std::size_t end = text.find('>', pos);
    if (end == std::string::npos) throw std::runtime_error(pvd_path.string() + ": truncated");
    const std::string tag = text.substr(pos, end - pos);
    std::string time, file;
    if (!attribute(tag, "file", file)) {
      throw std::runtime_error(pvd_path.string() + ": DataSet without file attribute");
    }
    PvdEntry entry;
    entry.file = xmlUnescape(file);
    if (attribute(tag, "timestep", time)) {
      char* parse_end = nullptr;
      entry.time_s = std::strtod(time.c_str(), &parse_end);
      if (parse_end == time.c_str()) {
        throw std::runtime_error(pvd_path.string() + ": bad timestep \"" + time + "\"");
      }
    }
    entries.push_back(entry);
    pos = end;
  }
  return entries;
}

void writePvd(const std::filesystem::path& pvd_path, const std::vector<PvdEntry>& entries) {
  writeTextAtomically(pvd_path, pvdText(entries));
}

}  // namespace undex::render
