// The plugin's generated server-manager XML against vtkSchlierenImageFilter, so
// the two cannot drift: every default_values against the getter of a freshly
// constructed filter, every enumeration (text -> value) against the filter's
// enums, and every group and visibility hint against the properties they name.
// A table below maps each XML property (its name, the Python name, and its
// command) to the filter's getter; an XML property the table lacks, or a table
// entry the XML lacks, is a failure. This table is the one list of the
// filter's defaults the tests hold. The XML is the one CMake generates
// (SCHLIEREN_PLUGIN_XML).
#include "FilterTestSupport.h"

#include "vtkCollection.h"
#include "vtkDataObject.h"
#include "vtkExecutive.h"
#include "vtkPVXMLElement.h"
#include "vtkPVXMLParser.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace {

using Filter = vtkSchlierenImageFilter;
using Problems = std::vector<std::string>;

struct EnumEntry {
  std::string text;
  int value;
};

// What the filter says about one XML property. Exactly one of numbers, text
// and none is set: the default as numbers, as a string, or "the XML has no
// default_values" (with what the filter must start with instead).
struct Expected {
  std::string name;
  std::string command;
  std::function<std::vector<double>(Filter*)> numbers;
  std::function<std::string(Filter*)> text;
  std::function<bool(Filter*)> none;
  std::vector<EnumEntry> enumeration; // the filter's enum, in the XML's words
  std::function<void(Filter*, int)> set;
  std::function<int(Filter*)> get;
};

Expected Numbers(const std::string& name, std::function<std::vector<double>(Filter*)> numbers) {
  Expected e;
  e.name = name;
  e.command = "Set" + name;
  e.numbers = std::move(numbers);
  return e;
}

Expected Text(const std::string& name, std::function<std::string(Filter*)> text) {
  Expected e;
  e.name = name;
  e.command = "Set" + name;
  e.text = std::move(text);
  return e;
}

Expected Enum(const std::string& name, std::function<void(Filter*, int)> set,
              std::function<int(Filter*)> get, std::vector<EnumEntry> entries) {
  Expected e = Numbers(name, [get](Filter* f) { return std::vector<double>{double(get(f))}; });
  e.enumeration = std::move(entries);
  e.set = std::move(set);
  e.get = std::move(get);
  return e;
}

// The filter reads the density from input array 0, pressure from 1 and
// temperature from 2 (vtkSchlierenImageFilter.h); the XML's default_values is
// that index with the name that asks for the array by name, which is what
// the filter does with the array unset.
Expected InputArray(const std::string& name, int index) {
  Expected e;
  e.name = name;
  e.command = "SetInputArrayToProcess";
  e.text = [index](Filter*) {
    return std::to_string(index) + ";0;0;0;" + Filter::GetAutomaticArrayName();
  };
  return e;
}

// Name is the XML name, the Python name and the filter's Set/Get name at once.
#define SCHLIEREN_SCALAR(Name)                                                                     \
  Numbers(#Name, [](Filter* f) { return std::vector<double>{double(f->Get##Name())}; })
#define SCHLIEREN_TEXT(Name) Text(#Name, [](Filter* f) { return std::string(f->Get##Name()); })
#define SCHLIEREN_ENUM(Name, ...)                                                                  \
  Enum(                                                                                            \
      #Name, [](Filter* f, int v) { f->Set##Name(v); }, [](Filter* f) { return f->Get##Name(); },  \
      {__VA_ARGS__})

std::vector<Expected> InputTable() {
  std::vector<Expected> t = {InputArray("Density", 0),
                             InputArray("Pressure", 1),
                             InputArray("Temperature", 2),
                             SCHLIEREN_ENUM(DensitySource, {"Density Array", Filter::DENSITY_ARRAY},
                                            {"Ideal Gas", Filter::IDEAL_GAS}),
                             SCHLIEREN_SCALAR(BackgroundPressure),
                             SCHLIEREN_SCALAR(GasConstant)};
  Expected species;
  species.name = "MassFractions";
  species.command = "AddMassFractionArray";
  // NoDefault in the XML: the list starts empty, in the filter too.
  species.none = [](Filter* f) { return f->GetNumberOfMassFractionArrays() == 0; };
  t.push_back(species);
  t.push_back(SCHLIEREN_TEXT(SpeciesCoefficients));
  return t;
}

std::vector<Expected> ImagingTable() {
  return {SCHLIEREN_ENUM(Mode, {"Shadowgraph", Filter::SHADOWGRAPH},
                         {"Schlieren", Filter::SCHLIEREN},
                         {"Interferometry", Filter::INTERFEROMETRY},
                         {"Background Oriented Schlieren", Filter::BACKGROUND_ORIENTED_SCHLIEREN}),
          SCHLIEREN_ENUM(ViewAxis, {"+X", Filter::PLUS_X}, {"-X", Filter::MINUS_X},
                         {"+Y", Filter::PLUS_Y}, {"-Y", Filter::MINUS_Y}, {"+Z", Filter::PLUS_Z},
                         {"-Z", Filter::MINUS_Z}),
          Numbers("ImageResolution",
                  [](Filter* f) {
                    return std::vector<double>{double(f->GetImageResolution()[0]),
                                               double(f->GetImageResolution()[1])};
                  }),
          Numbers("ImageWindow",
                  [](Filter* f) {
                    const double* w = f->GetImageWindow();
                    return std::vector<double>{w[0], w[1], w[2], w[3]};
                  }),
          Numbers("ReferenceTilt",
                  [](Filter* f) {
                    const double* t = f->GetReferenceTilt();
                    return std::vector<double>{t[0], t[1]};
                  }),
          SCHLIEREN_SCALAR(ScreenDistance),
          SCHLIEREN_SCALAR(LengthScale),
          SCHLIEREN_SCALAR(Wavelength),
          SCHLIEREN_SCALAR(GladstoneDaleCoefficient),
          SCHLIEREN_ENUM(FilmPlane, {"Focus Plane", Filter::FOCUS_PLANE},
                         {"XY Plane", Filter::XY_PLANE})};
}

std::vector<Expected> SensorTable() {
  return {SCHLIEREN_ENUM(Sensor, {"Irradiance", Filter::IRRADIANCE}, {"Camera", Filter::CAMERA}),
          SCHLIEREN_ENUM(BitDepth, {"8", 8}, {"10", 10}, {"12", 12}, {"14", 14}, {"16", 16}),
          SCHLIEREN_SCALAR(FullWellCapacity),
          SCHLIEREN_SCALAR(BackgroundLevel),
          SCHLIEREN_SCALAR(Gamma),
          SCHLIEREN_SCALAR(ReadNoise),
          SCHLIEREN_SCALAR(ShotNoise),
          SCHLIEREN_SCALAR(NoiseSeed),
          SCHLIEREN_SCALAR(FillFactor)};
}

std::vector<Expected> BenchTable() {
  return {SCHLIEREN_SCALAR(FocalLength),
          SCHLIEREN_ENUM(
              CutoffShape, {"None", Filter::NO_CUTOFF}, {"Knife Edge", Filter::KNIFE_EDGE},
              {"Circular Stop", Filter::CIRCULAR_STOP}, {"Annular Stop", Filter::ANNULAR_STOP},
              {"Graded Filter", Filter::GRADED_FILTER}, {"Colour Wheel", Filter::COLOUR_WHEEL}),
          SCHLIEREN_SCALAR(KnifeEdgeAngle),
          SCHLIEREN_SCALAR(Cutoff),
          SCHLIEREN_SCALAR(StopDiameter),
          SCHLIEREN_SCALAR(StopInnerDiameter),
          SCHLIEREN_SCALAR(GradedWidth),
          SCHLIEREN_SCALAR(ColourWheelRadius),
          SCHLIEREN_ENUM(SourceShape, {"Slit", Filter::SLIT}, {"Circle", Filter::CIRCLE}),
          SCHLIEREN_SCALAR(SourceSize),
          SCHLIEREN_ENUM(SourceModel, {"Analytic", Filter::ANALYTIC}, {"Sampled", Filter::SAMPLED}),
          SCHLIEREN_SCALAR(SourceSamples),
          SCHLIEREN_ENUM(SourceDirections, {"Traced", Filter::TRACED},
                         {"Perturbed", Filter::PERTURBED}),
          SCHLIEREN_ENUM(LensModel, {"Ideal", Filter::IDEAL_LENS}, {"Thick", Filter::THICK_LENS}),
          SCHLIEREN_SCALAR(LensDistance),
          SCHLIEREN_SCALAR(LensRadius1),
          SCHLIEREN_SCALAR(LensRadius2),
          SCHLIEREN_SCALAR(LensThickness),
          SCHLIEREN_SCALAR(GlassIndex),
          SCHLIEREN_SCALAR(LensAperture)};
}

std::vector<Expected> BosTable() {
  return {SCHLIEREN_SCALAR(BackgroundDistance), SCHLIEREN_SCALAR(DotSize),
          SCHLIEREN_SCALAR(DotDensity), SCHLIEREN_SCALAR(PatternSeed),
          SCHLIEREN_TEXT(BackgroundImage)};
}

std::vector<Expected> NumericsTable() {
  return {SCHLIEREN_ENUM(Accuracy, {"Draft", Filter::DRAFT}, {"Standard", Filter::STANDARD},
                         {"Reference", Filter::REFERENCE}, {"Custom", Filter::CUSTOM}),
          SCHLIEREN_SCALAR(BeamSubdivision),
          SCHLIEREN_ENUM(BeamRefinement, {"Uniform", Filter::UNIFORM_BEAMS},
                         {"Adaptive", Filter::ADAPTIVE_BEAMS}),
          SCHLIEREN_SCALAR(RefinementTolerance),
          SCHLIEREN_SCALAR(StepBudget),
          SCHLIEREN_SCALAR(MaxRefinementLevels),
          SCHLIEREN_SCALAR(StepSize),
          SCHLIEREN_SCALAR(StepTolerance),
          SCHLIEREN_SCALAR(LongestStep),
          SCHLIEREN_ENUM(Integrator, {"Taylor RK4", Filter::TAYLOR_RK4},
                         {"Euler RK4", Filter::EULER_RK4}),
          SCHLIEREN_SCALAR(BFEC),
          SCHLIEREN_ENUM(Sampling, {"Box", Filter::BOX}, {"Impulse", Filter::IMPULSE}),
          SCHLIEREN_ENUM(Gradient, {"Spline Derivative", Filter::SPLINE_DERIVATIVE},
                         {"Finite Difference", Filter::FINITE_DIFFERENCE},
                         {"Spectral", Filter::SPECTRAL}),
          SCHLIEREN_SCALAR(Upsampling),
          SCHLIEREN_SCALAR(ReconstructionSpacing),
          SCHLIEREN_ENUM(SolidBodies, {"Automatic", Filter::SOLID_AUTOMATIC},
                         {"All Gaps", Filter::SOLID_ALL_GAPS}, {"None", Filter::SOLID_NONE}),
          SCHLIEREN_SCALAR(ReconstructionLevels),
          SCHLIEREN_SCALAR(ReconstructionDegree)};
}

#undef SCHLIEREN_SCALAR
#undef SCHLIEREN_ENUM
#undef SCHLIEREN_TEXT

std::vector<Expected> Table() {
  std::vector<Expected> t;
  for (auto part :
       {InputTable(), ImagingTable(), SensorTable(), BenchTable(), BosTable(), NumericsTable()}) {
    t.insert(t.end(), part.begin(), part.end());
  }
  return t;
}

// --- The XML ----------------------------------------------------------------

vtkSmartPointer<vtkPVXMLElement> ReadProxy(const std::string& path) {
  vtkNew<vtkPVXMLParser> parser;
  parser->SetFileName(path.c_str());
  if (!parser->Parse() || !parser->GetRootElement()) {
    return nullptr;
  }
  vtkNew<vtkCollection> proxies;
  parser->GetRootElement()->GetElementsByName("SourceProxy", proxies, true);
  for (int i = 0; i < proxies->GetNumberOfItems(); ++i) {
    auto* proxy = vtkPVXMLElement::SafeDownCast(proxies->GetItemAsObject(i));
    if (std::string(proxy->GetAttributeOrEmpty("name")) == "SchlierenImage") {
      return proxy;
    }
  }
  return nullptr;
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The proxy's settings: every *Property element but the input and the
// information-only ones (reports that scripts read, set by no one).
std::vector<vtkPVXMLElement*> Settings(vtkPVXMLElement* proxy) {
  std::vector<vtkPVXMLElement*> out;
  for (unsigned i = 0; i < proxy->GetNumberOfNestedElements(); ++i) {
    vtkPVXMLElement* e = proxy->GetNestedElement(i);
    const std::string tag = e->GetName();
    if (EndsWith(tag, "Property") && tag != "InputProperty" &&
        std::string(e->GetAttributeOrEmpty("information_only")) != "1") {
      out.push_back(e);
    }
  }
  return out;
}

vtkPVXMLElement* Child(vtkPVXMLElement* e, const char* name) {
  return e ? e->FindNestedElementByName(name) : nullptr;
}

std::vector<EnumEntry> XmlEntries(vtkPVXMLElement* domain) {
  std::vector<EnumEntry> out;
  for (unsigned i = 0; domain && i < domain->GetNumberOfNestedElements(); ++i) {
    vtkPVXMLElement* entry = domain->GetNestedElement(i);
    int value = 0;
    if (std::string(entry->GetName()) == "Entry" && entry->GetScalarAttribute("value", &value)) {
      out.push_back({entry->GetAttributeOrEmpty("text"), value});
    }
  }
  return out;
}

std::vector<double> ParseNumbers(const char* text) {
  std::istringstream in(text);
  std::vector<double> out;
  double v;
  while (in >> v) {
    out.push_back(v);
  }
  return out;
}

std::string Join(const std::vector<double>& v) {
  std::ostringstream os;
  os.precision(15);
  for (std::size_t i = 0; i < v.size(); ++i) {
    os << (i ? " " : "") << v[i];
  }
  return os.str();
}

// Equal to a relative 1e-12: the filter may compute a default (degrees from
// radians) that the XML writes as a decimal.
bool SameNumbers(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::fabs(a[i] - b[i]) > 1e-12 * std::max(std::fabs(a[i]), std::fabs(b[i]))) {
      return false;
    }
  }
  return true;
}

// --- Defaults ---------------------------------------------------------------

void CompareDefault(vtkPVXMLElement* xml, const Expected& e, Problems& problems) {
  vtkNew<Filter> fresh;
  const char* xmlDefault = xml->GetAttribute("default_values");
  const std::string where = e.name + ": ";
  if (e.none) {
    if (xmlDefault) {
      problems.push_back(where + "the XML has default_values=\"" + xmlDefault +
                         "\" that the table does not cover");
    } else if (!e.none(fresh)) {
      problems.push_back(where + "the XML has no default, the filter does not start empty");
    }
  } else if (!xmlDefault) {
    problems.push_back(where + "no default_values in the XML");
  } else if (e.text && e.text(fresh) != xmlDefault) {
    problems.push_back(where + "XML default \"" + xmlDefault + "\", filter \"" + e.text(fresh) +
                       "\"");
  } else if (e.numbers && !SameNumbers(ParseNumbers(xmlDefault), e.numbers(fresh))) {
    problems.push_back(where + "XML default \"" + xmlDefault + "\", filter " +
                       Join(e.numbers(fresh)));
  }
}

Problems DefaultProblems(vtkPVXMLElement* proxy, const std::vector<Expected>& table) {
  Problems problems;
  std::map<std::string, const Expected*> byName;
  for (const Expected& e : table) {
    byName[e.name] = &e;
  }
  std::set<std::string> seen;
  for (vtkPVXMLElement* xml : Settings(proxy)) {
    const std::string name = xml->GetAttributeOrEmpty("name");
    const char* xmlDefault = xml->GetAttribute("default_values");
    if (!seen.insert(name).second) {
      problems.push_back(name + ": two XML properties of that name");
    } else if (!byName.count(name)) {
      problems.push_back(name + ": XML property (default_values=\"" +
                         (xmlDefault ? xmlDefault : "(none)") + "\") with no table entry");
    } else if (byName[name]->command != xml->GetAttributeOrEmpty("command")) {
      problems.push_back(name + ": XML command " + xml->GetAttributeOrEmpty("command") +
                         ", table " + byName[name]->command);
    } else {
      CompareDefault(xml, *byName[name], problems);
    }
  }
  for (const Expected& e : table) {
    if (!seen.count(e.name)) {
      problems.push_back(e.name + ": table entry with no XML property");
    }
  }
  return problems;
}

// --- Enumerations -----------------------------------------------------------

std::string Describe(const std::vector<EnumEntry>& entries) {
  std::string s;
  for (const EnumEntry& e : entries) {
    s += (s.empty() ? "" : ", ") + e.text + " -> " + std::to_string(e.value);
  }
  return "{" + s + "}";
}

void CompareEnumeration(vtkPVXMLElement* xml, const Expected& e, Problems& problems) {
  vtkPVXMLElement* domain = Child(xml, "EnumerationDomain");
  if (!domain && e.enumeration.empty()) {
    return;
  }
  const std::vector<EnumEntry> xmlEntries = XmlEntries(domain);
  if (e.enumeration.empty() || !domain) {
    problems.push_back(e.name + ": an enumeration in " + (domain ? "the XML" : "the table") +
                       " only");
    return;
  }
  std::map<std::string, int> filterValues;
  for (const EnumEntry& entry : e.enumeration) {
    filterValues[entry.text] = entry.value;
  }
  bool same = xmlEntries.size() == e.enumeration.size();
  for (const EnumEntry& entry : xmlEntries) {
    same = same && filterValues.count(entry.text) && filterValues[entry.text] == entry.value;
  }
  if (!same) {
    problems.push_back(e.name + ": XML entries " + Describe(xmlEntries) + " (" +
                       std::to_string(xmlEntries.size()) + "), filter " + Describe(e.enumeration) +
                       " (" + std::to_string(e.enumeration.size()) + ")");
  }
}

Problems EnumerationProblems(vtkPVXMLElement* proxy, const std::vector<Expected>& table) {
  Problems problems;
  for (vtkPVXMLElement* xml : Settings(proxy)) {
    for (const Expected& e : table) {
      if (e.name == xml->GetAttributeOrEmpty("name")) {
        CompareEnumeration(xml, e, problems);
      }
    }
  }
  return problems;
}

// The help page shows an enumeration's default as its raw value ("1"): each
// one's documentation names its default entry in words instead.
Problems UnnamedEnumerationDefaults(vtkPVXMLElement* proxy) {
  Problems problems;
  for (vtkPVXMLElement* xml : Settings(proxy)) {
    vtkPVXMLElement* domain = Child(xml, "EnumerationDomain");
    vtkPVXMLElement* doc = Child(xml, "Documentation");
    if (!domain) {
      continue;
    }
    std::string text;
    std::istringstream words(doc && doc->GetCharacterData() ? doc->GetCharacterData() : "");
    for (std::string w; words >> w;) {
      text += (text.empty() ? "" : " ") + w;
    }
    const int value = std::atoi(xml->GetAttributeOrEmpty("default_values"));
    for (const EnumEntry& entry : XmlEntries(domain)) {
      if (entry.value == value && text.find(entry.text + " (the default)") == std::string::npos &&
          text.find(entry.text + " is the default") == std::string::npos) {
        problems.push_back(std::string(xml->GetAttributeOrEmpty("name")) +
                           ": the documentation does not name its default, " + entry.text);
      }
    }
  }
  return problems;
}

// --- Groups and visibility hints --------------------------------------------

std::vector<vtkPVXMLElement*> Nested(vtkPVXMLElement* e, const char* name) {
  std::vector<vtkPVXMLElement*> out;
  for (unsigned i = 0; e && i < e->GetNumberOfNestedElements(); ++i) {
    if (std::string(e->GetNestedElement(i)->GetName()) == name) {
      out.push_back(e->GetNestedElement(i));
    }
  }
  return out;
}

Problems GroupProblems(vtkPVXMLElement* proxy) {
  Problems problems;
  std::map<std::string, int> membership;
  for (vtkPVXMLElement* p : Settings(proxy)) {
    membership[p->GetAttributeOrEmpty("name")] = 0;
  }
  membership["Input"] = 0;
  for (vtkPVXMLElement* group : Nested(proxy, "PropertyGroup")) {
    const std::string label = group->GetAttributeOrEmpty("label");
    if (label.empty()) {
      problems.push_back("a PropertyGroup without a label");
    }
    for (vtkPVXMLElement* member : Nested(group, "Property")) {
      const std::string name = member->GetAttributeOrEmpty("name");
      if (!membership.count(name)) {
        problems.push_back("group " + label + " lists " + name + ", not a property");
      } else {
        ++membership[name];
      }
    }
  }
  for (const auto& [name, count] : membership) {
    if (count != 1) {
      problems.push_back(name + ": in " + std::to_string(count) + " groups, not 1");
    }
  }
  return problems;
}

// The values each property can take: its enumeration's, or 0 and 1 for a boolean.
std::map<std::string, std::set<int>> ValueSets(vtkPVXMLElement* proxy) {
  std::map<std::string, std::set<int>> out;
  for (vtkPVXMLElement* p : Settings(proxy)) {
    std::set<int>& values = out[p->GetAttributeOrEmpty("name")];
    for (const EnumEntry& entry : XmlEntries(Child(p, "EnumerationDomain"))) {
      values.insert(entry.value);
    }
    if (Child(p, "BooleanDomain")) {
      values = {0, 1};
    }
  }
  return out;
}

// Generic decorators anywhere under hints (composites included).
void CollectDecorators(vtkPVXMLElement* e, std::vector<vtkPVXMLElement*>& out) {
  for (unsigned i = 0; e && i < e->GetNumberOfNestedElements(); ++i) {
    vtkPVXMLElement* child = e->GetNestedElement(i);
    if (std::string(child->GetAttributeOrEmpty("type")) == "GenericDecorator") {
      out.push_back(child);
    }
    CollectDecorators(child, out);
  }
}

std::vector<vtkPVXMLElement*> Decorators(vtkPVXMLElement* proxy) {
  std::vector<vtkPVXMLElement*> out;
  std::vector<vtkPVXMLElement*> owners = Settings(proxy);
  for (vtkPVXMLElement* group : Nested(proxy, "PropertyGroup")) {
    owners.push_back(group);
  }
  for (vtkPVXMLElement* owner : owners) {
    CollectDecorators(Child(owner, "Hints"), out);
  }
  return out;
}

// Each hint names a property and values that property can take.
Problems HintProblems(vtkPVXMLElement* proxy) {
  Problems problems;
  const auto valueSets = ValueSets(proxy);
  for (vtkPVXMLElement* d : Decorators(proxy)) {
    const std::string property = d->GetAttributeOrEmpty("property");
    const char* values =
        d->GetAttribute("values") ? d->GetAttribute("values") : d->GetAttributeOrEmpty("value");
    const auto found = valueSets.find(property);
    if (found == valueSets.end() || found->second.empty()) {
      problems.push_back("a visibility hint on " + property + ", not an enumeration or boolean");
      continue;
    }
    for (double v : ParseNumbers(values)) {
      if (!found->second.count(int(v))) {
        problems.push_back("a visibility hint on " + property + " = " + std::to_string(int(v)) +
                           ", not one of its values");
      }
    }
  }
  return problems;
}

Problems XmlProblems(vtkPVXMLElement* proxy) {
  const std::vector<Expected> table = Table();
  Problems all = DefaultProblems(proxy, table);
  for (const Problems& more :
       {EnumerationProblems(proxy, table), GroupProblems(proxy), HintProblems(proxy)}) {
    all.insert(all.end(), more.begin(), more.end());
  }
  return all;
}

void Report(const Problems& problems, const std::string& what) {
  for (const std::string& p : problems) {
    ADD_FAILURE() << what << ": " << p;
  }
}

// --- Enum ranges: the filter has no value the XML lacks ---------------------

vtkSmartPointer<vtkImageData> TinyVolume() {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(4, 4, 4);
  image->SetSpacing(1e-3, 1e-3, 1e-3);
  vtkNew<vtkFloatArray> rho;
  rho->SetName("rho");
  rho->SetNumberOfTuples(image->GetNumberOfPoints());
  rho->Fill(1.2f);
  image->GetPointData()->SetScalars(rho);
  return image;
}

// Whether the filter runs with the property at value, which its setter kept:
// a validating (not clamping) setter must then report an error. Schlieren
// mode and Custom accuracy bring every setting into play.
bool FilterRunsWith(const Expected& e, int value) {
  vtkSmartPointer<vtkImageData> volume = TinyVolume();
  vtkNew<Filter> f;
  f->SetInputData(volume);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
  f->SetImageResolution(2, 2);
  f->SetMode(Filter::SCHLIEREN);
  f->SetAccuracy(Filter::CUSTOM);
  f->SetSensor(Filter::CAMERA); // BitDepth is checked with the camera only
  e.set(f, value);
  return schlierentest::UpdateCollectingErrors(f).Filter.empty();
}

// Every listed value is accepted as it is; one past either end, and any gap, is clamped
// into the listed range or refused when the filter runs. So the filter's enum
// has exactly the listed values, and the XML (compared above) as many entries.
Problems RangeProblems(const Expected& e) {
  Problems problems;
  std::set<int> values;
  for (const EnumEntry& entry : e.enumeration) {
    vtkNew<Filter> f;
    e.set(f, entry.value);
    if (e.get(f) != entry.value) {
      problems.push_back(e.name + ": the filter turns " + entry.text + " (" +
                         std::to_string(entry.value) + ") into " + std::to_string(e.get(f)));
    }
    values.insert(entry.value);
  }
  const int lo = *values.begin(), hi = *values.rbegin();
  // A refusal means something only if the same run passes with a listed value.
  vtkNew<Filter> fresh;
  if (!FilterRunsWith(e, e.get(fresh))) {
    problems.push_back(e.name + ": the probe run fails even at the default");
  }
  // One past either end, and every gap between listed values (BitDepth's 9,
  // 11, ...).
  std::vector<int> probes = {lo - 1, hi + 1};
  for (int v = lo; v < hi; ++v) {
    if (!values.count(v)) {
      probes.push_back(v);
    }
  }
  for (int probe : probes) {
    vtkNew<Filter> f;
    e.set(f, probe);
    const int kept = e.get(f);
    if ((kept == probe && FilterRunsWith(e, probe)) || (kept != probe && !values.count(kept))) {
      problems.push_back(e.name + ": the filter accepts " + std::to_string(probe) + " (kept as " +
                         std::to_string(kept) + "), beyond the " + std::to_string(values.size()) +
                         " listed values");
    }
  }
  return problems;
}

// --- Cases ------------------------------------------------------------------

void EnumRanges() {
  int enums = 0;
  for (const Expected& e : Table()) {
    if (!e.enumeration.empty()) {
      ++enums;
      Report(RangeProblems(e), "enum range");
    }
  }
  std::cout << enums << " enumerations probed one past either end\n";
  EXPECT_TRUE(enums == 17) << "17 enumerations in the table, found " + std::to_string(enums);
}

void Summary(vtkPVXMLElement* proxy) {
  int defaults = 0, enums = 0, entries = 0;
  for (vtkPVXMLElement* p : Settings(proxy)) {
    defaults += p->GetAttribute("default_values") != nullptr;
    const auto list = XmlEntries(Child(p, "EnumerationDomain"));
    enums += !list.empty();
    entries += int(list.size());
  }
  std::cout << Settings(proxy).size() << " properties, " << defaults << " defaults, " << enums
            << " enumerations (" << entries << " entries), "
            << Nested(proxy, "PropertyGroup").size() << " groups, " << Decorators(proxy).size()
            << " visibility hints\n";
}

// The element with that tag and that name (or text) attribute, anywhere below e.
vtkPVXMLElement* Named(vtkPVXMLElement* e, const std::string& tag, const std::string& name) {
  vtkNew<vtkCollection> found;
  e->GetElementsByName(tag.c_str(), found, true);
  for (int i = 0; i < found->GetNumberOfItems(); ++i) {
    auto* x = vtkPVXMLElement::SafeDownCast(found->GetItemAsObject(i));
    if (name == x->GetAttributeOrEmpty("name") || name == x->GetAttributeOrEmpty("text")) {
      return x;
    }
  }
  throw std::runtime_error("no " + tag + " named " + name + " to mutate");
}

// Each mutation of a good XML must be caught, with a message naming it.
void DetectsDrift(const std::string& path) {
  const std::vector<std::pair<std::string, std::function<void(vtkPVXMLElement*)>>> mutations = {
      {"Wavelength",
       [](vtkPVXMLElement* p) {
         Named(p, "DoubleVectorProperty", "Wavelength")->SetAttribute("default_values", "633e-9");
       }},
      {"Exposure",
       [](vtkPVXMLElement* p) {
         vtkNew<vtkPVXMLElement> extra;
         extra->SetName("DoubleVectorProperty");
         extra->AddAttribute("name", "Exposure");
         extra->AddAttribute("command", "SetExposure");
         extra->AddAttribute("default_values", "1");
         p->AddNestedElement(extra);
       }},
      {"LensAperture",
       [](vtkPVXMLElement* p) {
         p->RemoveNestedElement(Named(p, "DoubleVectorProperty", "LensAperture"));
       }},
      {"SpeciesCoefficients",
       [](vtkPVXMLElement* p) {
         Named(p, "StringVectorProperty", "SpeciesCoefficients")
             ->SetAttribute("default_values", "x");
       }},
      {"Mode",
       [](vtkPVXMLElement* p) {
         Named(Named(p, "IntVectorProperty", "Mode"), "Entry", "Schlieren")
             ->SetAttribute("value", "2");
       }},
      {"ViewAxis",
       [](vtkPVXMLElement* p) {
         vtkPVXMLElement* domain =
             Child(Named(p, "IntVectorProperty", "ViewAxis"), "EnumerationDomain");
         domain->RemoveNestedElement(Named(domain, "Entry", "-Z"));
       }},
      {"MassFractions",
       [](vtkPVXMLElement* p) {
         Named(p, "StringVectorProperty", "MassFractions")->SetAttribute("default_values", "Y_CH4");
       }},
      {"not one of its values",
       [](vtkPVXMLElement* p) {
         vtkPVXMLElement* hints = Child(Named(p, "DoubleVectorProperty", "Cutoff"), "Hints");
         Child(hints, "PropertyWidgetDecorator")->SetAttribute("values", "9");
       }},
      {"BFEC: in 0 groups", [](vtkPVXMLElement* p) {
         vtkPVXMLElement* group = Named(p, "PropertyGroup", "numerics");
         group->RemoveNestedElement(Named(group, "Property", "BFEC"));
       }}};
  for (const auto& [expected, mutate] : mutations) {
    vtkSmartPointer<vtkPVXMLElement> proxy = ReadProxy(path);
    try {
      mutate(proxy);
    } catch (const std::exception& error) {
      ADD_FAILURE() << error.what();
      continue;
    }
    bool named = false;
    for (const std::string& p : XmlProblems(proxy)) {
      named = named || p.find(expected) != std::string::npos;
    }
    EXPECT_TRUE(named) << "a mutated XML is caught with a message naming '" + expected + "'";
  }
  std::cout << mutations.size() << " mutations tried\n";
}

} // namespace

class PluginXml : public ::testing::Test {
protected:
  void SetUp() override {
    this->Proxy = ReadProxy(this->Path);
    ASSERT_TRUE(this->Proxy) << "no SourceProxy SchlierenImage in " << this->Path;
  }
  const std::string Path = SCHLIEREN_PLUGIN_XML;
  vtkSmartPointer<vtkPVXMLElement> Proxy;
};

TEST_F(PluginXml, DefaultsAreTheFilters) {
  Summary(this->Proxy);
  Report(DefaultProblems(this->Proxy, Table()), "defaults");
}

TEST_F(PluginXml, EnumerationsAreTheFilters) {
  Report(EnumerationProblems(this->Proxy, Table()), "enumerations");
}

TEST_F(PluginXml, EnumerationDocsNameTheirDefault) {
  Report(UnnamedEnumerationDefaults(this->Proxy), "enumeration defaults");
}

TEST_F(PluginXml, FilterEnumsHaveNoValueTheXmlLacks) {
  EnumRanges();
}

TEST_F(PluginXml, GroupsAndHintsNameRealProperties) {
  Report(GroupProblems(this->Proxy), "groups");
  Report(HintProblems(this->Proxy), "hints");
}

TEST_F(PluginXml, CatchesEveryKindOfDrift) {
  EXPECT_TRUE(XmlProblems(this->Proxy).empty()) << "the XML as built has no problems";
  DetectsDrift(this->Path);
}
