#pragma once

#include <cctype>
#include <string>
#include <vector>

namespace semloc::test {

// A small well-formedness check for the SVG (and HTML-ish) text semloc writes: every element is
// closed in order, text and attribute values hold no raw '<' and every '&' starts an entity,
// attribute values are quoted. Returns "" when fine, else the first problem. `void_elements`
// lists HTML elements that have no closing tag (e.g. "meta", "img").
inline std::string checkMarkup(const std::string& s,
                               const std::vector<std::string>& void_elements = {}) {
  std::vector<std::string> stack;
  auto entity_ok = [&](size_t i) {
    const size_t semi = s.find(';', i);
    if (semi == std::string::npos || semi - i > 8) return false;
    for (size_t k = i + 1; k < semi; ++k)
      if (!std::isalnum(static_cast<unsigned char>(s[k])) && s[k] != '#') return false;
    return semi > i + 1;
  };
  size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '&') {
      if (!entity_ok(i)) return "bare '&' at " + std::to_string(i);
      ++i;
      continue;
    }
    if (s[i] == '>') return "bare '>' in text at " + std::to_string(i);
    if (s[i] != '<') {
      ++i;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const size_t e = s.find("-->", i);
      if (e == std::string::npos) return "unclosed comment";
      i = e + 3;
      continue;
    }
    if (s.compare(i, 2, "<!") == 0) {  // doctype
      const size_t e = s.find('>', i);
      if (e == std::string::npos) return "unclosed <!";
      i = e + 1;
      continue;
    }
    const bool closing = i + 1 < s.size() && s[i + 1] == '/';
    size_t j = i + (closing ? 2 : 1);
    size_t name_end = j;
    while (name_end < s.size() && (std::isalnum(static_cast<unsigned char>(s[name_end])) ||
                                   s[name_end] == '-' || s[name_end] == ':'))
      ++name_end;
    const std::string name = s.substr(j, name_end - j);
    if (name.empty()) return "bad tag at " + std::to_string(i);
    // Scan attributes: quoted values only.
    size_t k = name_end;
    bool self_closing = false;
    for (;;) {
      if (k >= s.size()) return "unterminated tag <" + name;
      const char c = s[k];
      if (c == '>') break;
      if (c == '/' && k + 1 < s.size() && s[k + 1] == '>') {
        self_closing = true;
        ++k;
        break;
      }
      if (c == '<') return "'<' inside tag <" + name;
      if (c == '=') {
        const char q = k + 1 < s.size() ? s[k + 1] : '\0';
        if (q != '"' && q != '\'') return "unquoted attribute in <" + name;
        const size_t e = s.find(q, k + 2);
        if (e == std::string::npos) return "unterminated attribute in <" + name;
        for (size_t a = k + 2; a < e; ++a) {
          if (s[a] == '<') return "raw '<' in an attribute of <" + name;
          if (s[a] == '&' && !entity_ok(a)) return "bare '&' in an attribute of <" + name;
        }
        k = e + 1;
        continue;
      }
      ++k;
    }
    i = k + 1;
    if (closing) {
      if (stack.empty() || stack.back() != name)
        return "</" + name + "> closes <" +
               (stack.empty() ? std::string("nothing") : stack.back()) + ">";
      stack.pop_back();
      continue;
    }
    if (self_closing) continue;
    bool is_void = false;
    for (const auto& v : void_elements) is_void = is_void || v == name;
    if (is_void) continue;
    if (name == "style" || name == "script") {  // raw text up to the closing tag
      const size_t e = s.find("</" + name + ">", i);
      if (e == std::string::npos) return "unclosed <" + name + ">";
      i = e + name.size() + 3;
      continue;
    }
    stack.push_back(name);
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  return "";
}

}  // namespace semloc::test
