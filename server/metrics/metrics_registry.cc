#include "server/metrics/metrics_registry.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "absl/hash/hash.h"
#include "absl/strings/str_cat.h"

namespace mirage::server::metrics {
namespace {

[[noreturn]] void Fatal(absl::string_view message) {
  std::fprintf(stderr, "metrics registry: %.*s\n", static_cast<int>(message.size()),
               message.data());
  std::abort();
}

bool IsMetricName(absl::string_view name) {
  if (name.empty()) return false;
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':';
    if (!alpha && !(i > 0 && c >= '0' && c <= '9')) return false;
  }
  return true;
}

bool IsLabelName(absl::string_view name) {
  if (name.empty() || name.substr(0, 2) == "__") return false;
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    if (!alpha && !(i > 0 && c >= '0' && c <= '9')) return false;
  }
  return true;
}

const char* TypeName(MetricType type) {
  switch (type) {
    case MetricType::kCounter:
      return "counter";
    case MetricType::kGauge:
      return "gauge";
    case MetricType::kHistogram:
      return "histogram";
  }
  return "untyped";
}

void AddAtomic(std::atomic<double>* target, double delta) {
  double old = target->load(std::memory_order_relaxed);
  while (!target->compare_exchange_weak(old, old + delta, std::memory_order_relaxed)) {
  }
}

// Exact powers of ten (10^k for k <= 22 are doubles).
double PowerOfTen(int exponent) {
  double p = 1.0;
  for (int i = 0; i < std::abs(exponent); ++i) p *= 10.0;
  return p;
}

// The names of the samples a family writes (a histogram writes three beside its own name).
std::vector<std::string> SampleNames(const FamilyBase& family) {
  if (family.type() != MetricType::kHistogram) return {family.name()};
  return {family.name(), family.name() + "_bucket", family.name() + "_sum",
          family.name() + "_count"};
}

}  // namespace

void Gauge::Add(double delta) { AddAtomic(&value_, delta); }

Histogram::Histogram(const std::vector<double>* bounds)
    : bounds_(bounds), counts_(new std::atomic<uint64_t>[bounds->size() + 1]) {
  for (size_t i = 0; i <= bounds_->size(); ++i) counts_[i].store(0, std::memory_order_relaxed);
}

void Histogram::Observe(double value) {
  const size_t bucket =
      std::isnan(value)
          ? bounds_->size()
          : static_cast<size_t>(std::lower_bound(bounds_->begin(), bounds_->end(), value) -
                                bounds_->begin());
  counts_[bucket].fetch_add(1, std::memory_order_relaxed);
  AddAtomic(&sum_, value);
}

Histogram::Snapshot Histogram::Collect() const {
  Snapshot s;
  s.cumulative.resize(bounds_->size() + 1);
  uint64_t running = 0;
  for (size_t i = 0; i <= bounds_->size(); ++i) {
    running += counts_[i].load(std::memory_order_relaxed);
    s.cumulative[i] = running;
  }
  s.count = running;
  s.sum = sum_.load(std::memory_order_relaxed);
  return s;
}

FamilyBase::FamilyBase(std::string name, std::string help, MetricType type,
                       std::vector<std::string> label_names)
    : name_(std::move(name)),
      help_(std::move(help)),
      type_(type),
      label_names_(std::move(label_names)) {
  if (!IsMetricName(name_)) Fatal(absl::StrCat("invalid metric name '", name_, "'"));
  for (size_t i = 0; i < label_names_.size(); ++i) {
    const std::string& label = label_names_[i];
    if (!IsLabelName(label) || (type_ == MetricType::kHistogram && label == "le")) {
      Fatal(absl::StrCat("invalid label name '", label, "' in ", name_));
    }
    for (size_t j = 0; j < i; ++j) {
      if (label_names_[j] == label) Fatal(absl::StrCat("duplicate label '", label, "' in ", name_));
    }
  }
}

void FamilyBase::CheckArity(size_t values) const {
  if (values != label_names_.size()) {
    Fatal(absl::StrCat(name_, ": ", values, " label values for ", label_names_.size(), " labels"));
  }
}

std::string FamilyBase::RenderLabelPairs(absl::Span<const absl::string_view> values) const {
  std::string pairs;
  for (size_t i = 0; i < values.size(); ++i) {
    absl::StrAppend(&pairs, i == 0 ? "" : ",", label_names_[i], "=\"", EscapeLabelValue(values[i]),
                    "\"");
  }
  return pairs;
}

size_t LabelValuesHash::operator()(absl::Span<const absl::string_view> values) const {
  size_t h = values.size();
  for (absl::string_view v : values) h = h * 1000003u ^ absl::Hash<absl::string_view>()(v);
  return h;
}

size_t LabelValuesHash::operator()(const std::vector<std::string>& values) const {
  size_t h = values.size();
  for (const std::string& v : values) h = h * 1000003u ^ absl::Hash<absl::string_view>()(v);
  return h;
}

template <typename T>
Family<T>::Family(std::string name, std::string help, MetricType type,
                  std::vector<std::string> label_names, std::vector<double> bounds)
    : FamilyBase(std::move(name), std::move(help), type, std::move(label_names)),
      bounds_(std::move(bounds)) {
  // A family without labels has its one series from the start (a counter reads 0, not absent).
  if (FamilyBase::label_names().empty()) Get();
}

template <typename T>
std::unique_ptr<T> Family<T>::NewChild() const {
  if constexpr (std::is_same_v<T, Histogram>) {
    return std::make_unique<Histogram>(&bounds_);
  } else {
    return std::make_unique<T>();
  }
}

template <typename T>
T& Family<T>::WithLabels(absl::Span<const absl::string_view> values) {
  CheckArity(values.size());
  {
    absl::ReaderMutexLock lock(&mutex_);
    auto it = children_.find(values);
    if (it != children_.end()) return *it->second.metric;
  }
  absl::MutexLock lock(&mutex_);
  auto it = children_.find(values);
  if (it != children_.end()) return *it->second.metric;
  std::vector<std::string> key(values.begin(), values.end());
  Child child{RenderLabelPairs(values), NewChild()};
  T& metric = *child.metric;
  children_.emplace(std::move(key), std::move(child));
  return metric;
}

template <typename T>
void Family<T>::Remove(absl::Span<const absl::string_view> values) {
  CheckArity(values.size());
  absl::MutexLock lock(&mutex_);
  auto it = children_.find(values);
  if (it != children_.end()) children_.erase(it);
}

template <typename T>
void Family<T>::Clear() {
  absl::MutexLock lock(&mutex_);
  children_.clear();
}

template <typename T>
size_t Family<T>::size() const {
  absl::ReaderMutexLock lock(&mutex_);
  return children_.size();
}

template <typename T>
void Family<T>::RenderChild(const std::string& pairs, const T& child, std::string* out) const {
  const std::string braces = pairs.empty() ? "" : absl::StrCat("{", pairs, "}");
  if constexpr (std::is_same_v<T, Counter>) {
    absl::StrAppend(out, name(), braces, " ", child.Value(), "\n");
  } else if constexpr (std::is_same_v<T, Gauge>) {
    absl::StrAppend(out, name(), braces, " ", FormatValue(child.Value()), "\n");
  } else {
    const Histogram::Snapshot s = child.Collect();
    const absl::string_view comma = pairs.empty() ? "" : ",";
    for (size_t i = 0; i < s.cumulative.size(); ++i) {
      const std::string le = i < bounds_.size() ? FormatValue(bounds_[i]) : "+Inf";
      absl::StrAppend(out, name(), "_bucket{", pairs, comma, "le=\"", le, "\"} ", s.cumulative[i],
                      "\n");
    }
    absl::StrAppend(out, name(), "_sum", braces, " ", FormatValue(s.sum), "\n");
    absl::StrAppend(out, name(), "_count", braces, " ", s.count, "\n");
  }
}

template <typename T>
void Family<T>::Render(std::string* out) const {
  absl::StrAppend(out, "# HELP ", name(), " ", EscapeHelp(help()), "\n");
  absl::StrAppend(out, "# TYPE ", name(), " ", TypeName(type()), "\n");
  absl::ReaderMutexLock lock(&mutex_);
  std::vector<const std::pair<const std::vector<std::string>, Child>*> sorted;
  sorted.reserve(children_.size());
  for (const auto& entry : children_) sorted.push_back(&entry);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto* a, const auto* b) { return a->first < b->first; });
  for (const auto* entry : sorted)
    RenderChild(entry->second.label_pairs, *entry->second.metric, out);
}

template class Family<Counter>;
template class Family<Gauge>;
template class Family<Histogram>;

void ReplaceAll(Family<Gauge>* family,
                const std::vector<std::pair<std::vector<std::string>, double>>& series) {
  // Build the new children outside the lock, then swap them in under it.
  Family<Gauge>::ChildMap fresh;
  for (const auto& [values, value] : series) {
    const std::vector<absl::string_view> views(values.begin(), values.end());
    family->CheckArity(views.size());
    auto child = std::make_unique<Gauge>();
    child->Set(value);
    fresh.insert_or_assign(values,
                           Family<Gauge>::Child{family->RenderLabelPairs(views), std::move(child)});
  }
  absl::MutexLock lock(&family->mutex_);
  family->children_.swap(fresh);
}

CounterFamily& MetricsRegistry::AddCounter(std::string name, std::string help,
                                           std::vector<std::string> label_names) {
  auto family =
      std::make_unique<CounterFamily>(std::move(name), std::move(help), MetricType::kCounter,
                                      std::move(label_names), std::vector<double>{});
  CounterFamily& ref = *family;
  Register(std::move(family));
  return ref;
}

GaugeFamily& MetricsRegistry::AddGauge(std::string name, std::string help,
                                       std::vector<std::string> label_names) {
  auto family = std::make_unique<GaugeFamily>(std::move(name), std::move(help), MetricType::kGauge,
                                              std::move(label_names), std::vector<double>{});
  GaugeFamily& ref = *family;
  Register(std::move(family));
  return ref;
}

HistogramFamily& MetricsRegistry::AddHistogram(std::string name, std::string help,
                                               std::vector<std::string> label_names,
                                               std::vector<double> bounds) {
  if (bounds.empty()) Fatal(absl::StrCat(name, ": a histogram needs at least one bound"));
  for (size_t i = 0; i < bounds.size(); ++i) {
    if (!std::isfinite(bounds[i]) || (i > 0 && !(bounds[i] > bounds[i - 1]))) {
      Fatal(absl::StrCat(name, ": bounds must be finite and strictly increasing"));
    }
  }
  auto family =
      std::make_unique<HistogramFamily>(std::move(name), std::move(help), MetricType::kHistogram,
                                        std::move(label_names), std::move(bounds));
  HistogramFamily& ref = *family;
  Register(std::move(family));
  return ref;
}

void MetricsRegistry::Register(std::unique_ptr<FamilyBase> family) {
  absl::MutexLock lock(&mutex_);
  const std::vector<std::string> names = SampleNames(*family);
  for (const auto& existing : families_) {
    for (const std::string& taken : SampleNames(*existing)) {
      if (std::find(names.begin(), names.end(), taken) != names.end()) {
        Fatal(absl::StrCat("'", family->name(), "' clashes with the family '", existing->name(),
                           "'"));
      }
    }
  }
  families_.push_back(std::move(family));
}

std::string MetricsRegistry::Render() const {
  std::string out;
  absl::ReaderMutexLock lock(&mutex_);
  for (const auto& family : families_) family->Render(&out);
  return out;
}

std::vector<double> ExponentialBuckets(double start, double factor, int count) {
  if (!(start > 0.0) || !(factor > 1.0) || count < 1) Fatal("ExponentialBuckets: bad arguments");
  std::vector<double> bounds;
  double b = start;
  for (int i = 0; i < count; ++i, b *= factor) bounds.push_back(b);
  return bounds;
}

std::vector<double> DecadeBuckets(int lowest_exponent, int highest_exponent) {
  if (lowest_exponent >= highest_exponent || lowest_exponent < -22 || highest_exponent > 22) {
    Fatal("DecadeBuckets: bad exponents");
  }
  // m / 10^k and m * 10^k of exact operands round once: the double nearest "m e-k".
  auto scaled = [](double mantissa, int exponent) {
    return exponent < 0 ? mantissa / PowerOfTen(exponent) : mantissa * PowerOfTen(exponent);
  };
  std::vector<double> bounds;
  for (int e = lowest_exponent; e < highest_exponent; ++e) {
    for (double m : {1.0, 2.5, 5.0}) bounds.push_back(scaled(m, e));
  }
  bounds.push_back(scaled(1.0, highest_exponent));
  return bounds;
}

std::string FormatValue(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  // The shortest round-trip digits, laid out as Go's strconv.FormatFloat(v, 'g', -1, 64):
  // exponent form (two exponent digits at least) when the exponent is < -4 or >= 6.
  char buf[64];
  const std::to_chars_result r =
      std::to_chars(buf, buf + sizeof(buf), value, std::chars_format::scientific);
  const absl::string_view sci(buf, static_cast<size_t>(r.ptr - buf));  // "-d.ddde+XX"
  const size_t e_pos = sci.find('e');
  const bool negative = sci[0] == '-';
  std::string digits;
  for (char c : sci.substr(negative ? 1 : 0, e_pos - (negative ? 1 : 0))) {
    if (c != '.') digits.push_back(c);
  }
  int exponent = 0;
  std::from_chars(sci.data() + e_pos + (sci[e_pos + 1] == '+' ? 2 : 1), sci.data() + sci.size(),
                  exponent);
  std::string out = negative ? "-" : "";
  const int nd = static_cast<int>(digits.size());
  if (exponent < -4 || exponent >= 6) {
    out.push_back(digits[0]);
    if (nd > 1) absl::StrAppend(&out, ".", absl::string_view(digits).substr(1));
    const int abs_exp = std::abs(exponent);
    absl::StrAppend(&out, exponent < 0 ? "e-" : "e+", abs_exp < 10 ? "0" : "", abs_exp);
    return out;
  }
  const int point = exponent + 1;  // digits before the decimal point
  if (point <= 0) {
    absl::StrAppend(&out, "0.", std::string(static_cast<size_t>(-point), '0'), digits);
  } else if (point >= nd) {
    absl::StrAppend(&out, digits, std::string(static_cast<size_t>(point - nd), '0'));
  } else {
    absl::StrAppend(&out, absl::string_view(digits).substr(0, static_cast<size_t>(point)), ".",
                    absl::string_view(digits).substr(static_cast<size_t>(point)));
  }
  return out;
}

std::string EscapeLabelValue(absl::string_view value) {
  std::string out;
  out.reserve(value.size());
  for (char c : value) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '"') {
      out += "\\\"";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::string EscapeHelp(absl::string_view help) {
  std::string out;
  out.reserve(help.size());
  for (char c : help) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace mirage::server::metrics
