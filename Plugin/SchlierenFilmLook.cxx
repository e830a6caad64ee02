// The film's first look in ParaView: the Grayscale preset over the filter's
// GreyRange (undisturbed light at mid-grey, or the counts' full scale), in a
// colour map of its own, so that a shadowgraph's 0 .. 2 and a knife edge's
// 0 .. 2 (1 - Cutoff) do not share one. The XML's hints choose the view and the
// representation but cannot choose a colour map, so the plugin, once loaded
// into a client, watches what the client registers: a film's new
// representation is given a separate colour map, made grey. A map the user
// edits later stays theirs.
#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataObject.h"
#include "vtkNew.h"
#include "vtkPVArrayInformation.h"
#include "vtkPVDataInformation.h"
#include "vtkSMInputProperty.h"
#include "vtkSMPVRepresentationProxy.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxyManager.h"
#include "vtkSMRenderViewProxy.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkSMSourceProxy.h"
#include "vtkSMTransferFunctionManager.h"
#include "vtkSMTransferFunctionProxy.h"
#include "vtkWeakPointer.h"

#include <string>
#include <vector>

namespace {

// The Schlieren Image filter whose film (output 0) a representation shows.
vtkSMSourceProxy* FilmProducer(vtkSMProxy* representation) {
  auto* input = vtkSMInputProperty::SafeDownCast(representation->GetProperty("Input"));
  if (!input || input->GetNumberOfProxies() < 1 || input->GetOutputPortForConnection(0) != 0 ||
      !representation->GetProperty("UseSeparateColorMap")) {
    return nullptr;
  }
  auto* producer = vtkSMSourceProxy::SafeDownCast(input->GetProxy(0));
  const char* name = producer ? producer->GetXMLName() : nullptr;
  return name && std::string(name) == "SchlierenImage" ? producer : nullptr;
}

// The film's arrays the grey look applies to.
bool FilmArray(const std::string& array) {
  return array == "Grey8" || array == "Irradiance" || array == "Counts";
}

// Each colour map's control points as the plugin last set them: a map that
// still holds them follows the film's GreyRange; one the user rescaled or
// edited in any way stays theirs.
struct GreyMap {
  vtkWeakPointer<vtkSMProxy> lut;
  std::vector<double> points;
};
std::vector<GreyMap>& GreyMaps() {
  static std::vector<GreyMap> maps;
  return maps;
}

GreyMap* Recorded(vtkSMProxy* lut) {
  for (GreyMap& m : GreyMaps()) {
    if (m.lut == lut) {
      return &m;
    }
  }
  return nullptr;
}

std::vector<double> ControlPoints(vtkSMProxy* lut) {
  vtkSMPropertyHelper points(lut, "RGBPoints");
  std::vector<double> out(points.GetNumberOfElements());
  for (unsigned k = 0; k < out.size(); ++k) {
    out[k] = points.GetAsDouble(k);
  }
  return out;
}

bool StillOurs(vtkSMProxy* lut) {
  const GreyMap* m = Recorded(lut);
  return m && ControlPoints(lut) == m->points;
}

void MakeGrey(vtkSMProxy* lut, vtkSMSourceProxy* producer, const std::string& array) {
  vtkPVDataInformation* data = producer->GetDataInformation(0);
  // Counts over GreyRange (the counts' full scale under a camera), Irradiance
  // over its own IrradianceGreyRange; Grey8 holds GreyRange as 0 .. 255.
  const char* field = array == "Irradiance" ? "IrradianceGreyRange" : "GreyRange";
  vtkPVArrayInformation* grey =
      data ? data->GetArrayInformation(field, vtkDataObject::FIELD) : nullptr;
  if (!grey) {
    return; // no film (the filter reported an error): ParaView's defaults stay
  }
  double range[2] = {0, 255};
  if (array != "Grey8") {
    grey->GetComponentRange(0, range);
  }
  vtkSMTransferFunctionProxy::ApplyPreset(lut, "Grayscale", /*rescale=*/false);
  vtkSMTransferFunctionProxy::RescaleTransferFunction(lut, range[0], range[1]);
  // Kept when ParaView rescales colour maps to the data after each Apply.
  vtkSMPropertyHelper(lut, "AutomaticRescaleRangeMode").Set(vtkSMTransferFunctionManager::NEVER);
  lut->UpdateVTKObjects();
  GreyMap* m = Recorded(lut);
  if (!m) {
    GreyMaps().push_back({lut, {}});
    m = &GreyMaps().back();
  }
  m->points = ControlPoints(lut); // as read back (a degenerate range is widened)
}

// The films' representations set up so far, to follow their settings.
std::vector<vtkWeakPointer<vtkSMProxy>>& Films() {
  static std::vector<vtkWeakPointer<vtkSMProxy>> films;
  return films;
}

bool IsFilm(vtkSMProxy* representation) {
  for (vtkSMProxy* f : Films()) {
    if (f == representation) {
      return true;
    }
  }
  return false;
}

// A film was rendered again (Mode, Cutoff or Sensor may have moved its
// GreyRange): its grey maps that are still ours follow.
void FilmUpdated(vtkObject* caller, unsigned long, void*, void*) {
  for (vtkSMProxy* representation : Films()) {
    vtkSMSourceProxy* producer = representation ? FilmProducer(representation) : nullptr;
    if (producer != caller) {
      continue;
    }
    const std::string array =
        vtkSMPropertyHelper(representation, "ColorArrayName").GetInputArrayNameToProcess();
    vtkSMProxy* lut = vtkSMPropertyHelper(representation, "LookupTable").GetAsProxy();
    if (lut && FilmArray(array) && StillOurs(lut)) {
      MakeGrey(lut, producer, array);
    }
  }
}

void Follow(vtkSMProxy* representation, vtkSMSourceProxy* producer) {
  if (IsFilm(representation)) {
    return;
  }
  Films().emplace_back(representation);
  static std::vector<vtkWeakPointer<vtkSMSourceProxy>> watched;
  for (vtkSMSourceProxy* p : watched) {
    if (p == producer) {
      return;
    }
  }
  watched.emplace_back(producer);
  vtkNew<vtkCallbackCommand> updated;
  updated->SetCallback(FilmUpdated);
  producer->AddObserver(vtkCommand::UpdateDataEvent, updated);
}

// Films' new representations, made grey once they are in a view: ParaView
// sets up their colour maps after registering them.
std::vector<vtkWeakPointer<vtkSMProxy>>& Pending() {
  static std::vector<vtkWeakPointer<vtkSMProxy>> pending;
  return pending;
}

void MakeFilmGrey(vtkSMProxy* representation) {
  vtkSMSourceProxy* producer = FilmProducer(representation);
  if (!producer || !vtkSMPVRepresentationProxy::GetUsingScalarColoring(representation)) {
    return;
  }
  // Coloured by the film's scalars in the map shared by that array's name:
  // the same array again, in a map of its own.
  vtkSMPropertyHelper colour(representation, "ColorArrayName");
  const std::string array = colour.GetInputArrayNameToProcess();
  vtkSMPropertyHelper(representation, "UseSeparateColorMap").Set(1);
  vtkSMPVRepresentationProxy::SetScalarColoring(representation, array.c_str(),
                                                colour.GetInputArrayAssociation());
  if (vtkSMProxy* lut = vtkSMPropertyHelper(representation, "LookupTable").GetAsProxy()) {
    MakeGrey(lut, producer, array);
  }
  representation->UpdateVTKObjects();
  Follow(representation, producer);
}

void Registered(vtkObject*, unsigned long, void*, void* callData) {
  auto* info = static_cast<vtkSMProxyManager::RegisteredProxyInformation*>(callData);
  if (info && info->Type == vtkSMProxyManager::RegisteredProxyInformation::PROXY && info->Proxy &&
      info->GroupName && std::string(info->GroupName) == "representations" &&
      FilmProducer(info->Proxy)) {
    Pending().emplace_back(info->Proxy);
  }
}

// In a film view, the camera looks at a new film along its flat axis, with
// image v up (as ParaView's GUI turns it for the first dataset of a view):
// then a film joining a film view of another axis is not seen edge-on.
void FaceFilm(vtkSMProxy* view, vtkSMProxy* representation) {
  auto* render = vtkSMRenderViewProxy::SafeDownCast(view);
  vtkSMSourceProxy* producer = FilmProducer(representation);
  vtkPVDataInformation* data = producer ? producer->GetDataInformation(0) : nullptr;
  if (!render || !data) {
    return;
  }
  // A 3D view is turned only when the film is all it shows, as the GUI turns
  // a view to the first flat dataset it shows.
  if (std::string(view->GetXMLName()) != "SchlierenFilmView") {
    vtkSMPropertyHelper shown(view, "Representations");
    for (unsigned k = 0; k < shown.GetNumberOfElements(); ++k) {
      vtkSMProxy* other = shown.GetAsProxy(k);
      if (other && other != representation && other->GetProperty("Visibility") &&
          vtkSMPropertyHelper(other, "Visibility").GetAsInt() != 0) {
        return;
      }
    }
  }
  double b[6];
  data->GetBounds(b);
  for (int flat = 0; flat < 3; ++flat) {
    if (b[2 * flat] == b[2 * flat + 1]) {
      double focal[3], position[3], up[3] = {0, 0, 0};
      for (int a = 0; a < 3; ++a) {
        focal[a] = position[a] = 0.5 * (b[2 * a] + b[2 * a + 1]);
      }
      position[flat] += 1.0;
      up[(flat + 2) % 3] = 1.0;
      vtkSMPropertyHelper(view, "CameraFocalPoint").Set(focal, 3);
      vtkSMPropertyHelper(view, "CameraPosition").Set(position, 3);
      vtkSMPropertyHelper(view, "CameraViewUp").Set(up, 3);
      view->UpdateVTKObjects();
      render->ResetCamera(b);
      return;
    }
  }
}

// A film coloured by another of its arrays (the toolbar, ColorBy): that
// array's map made grey over GreyRange too, unless the user made it theirs.
void Recoloured(vtkSMProxy* representation) {
  vtkSMSourceProxy* producer = FilmProducer(representation);
  const std::string array =
      vtkSMPropertyHelper(representation, "ColorArrayName").GetInputArrayNameToProcess();
  vtkSMProxy* lut = vtkSMPropertyHelper(representation, "LookupTable").GetAsProxy();
  // A map shared with other datasets (Use Separate Color Map off) is left
  // alone: making it grey would change them too.
  const bool separate = vtkSMPropertyHelper(representation, "UseSeparateColorMap").GetAsInt() != 0;
  if (producer && lut && separate && FilmArray(array) && (!Recorded(lut) || StillOurs(lut))) {
    MakeGrey(lut, producer, array);
  }
}

// A view's representations changed: the pending films in it are set up. A
// film's colour map changed: Recoloured.
void Modified(vtkObject*, unsigned long, void*, void* callData) {
  auto* info = static_cast<vtkSMProxyManager::ModifiedPropertyInformation*>(callData);
  if (info && info->Proxy && info->PropertyName &&
      std::string(info->PropertyName) == "LookupTable" && IsFilm(info->Proxy)) {
    Recoloured(info->Proxy);
    return;
  }
  if (Pending().empty() || !info || !info->Proxy || !info->PropertyName ||
      std::string(info->PropertyName) != "Representations") {
    return;
  }
  const std::vector<vtkWeakPointer<vtkSMProxy>> films = std::move(Pending());
  Pending().clear();
  for (vtkSMProxy* film : films) {
    if (film) {
      MakeFilmGrey(film);
      FaceFilm(info->Proxy, film);
    }
  }
}

void Watch(vtkSMSessionProxyManager* pxm) {
  static vtkSMSessionProxyManager* watched = nullptr;
  if (!pxm || pxm == watched) {
    return;
  }
  vtkNew<vtkCallbackCommand> registered, modified;
  registered->SetCallback(Registered);
  modified->SetCallback(Modified);
  pxm->AddObserver(vtkCommand::RegisterEvent, registered);
  pxm->AddObserver(vtkCommand::PropertyModifiedEvent, modified);
  watched = pxm;
}

void SessionChanged(vtkObject*, unsigned long, void*, void*) {
  Watch(vtkSMProxyManager::GetProxyManager()->GetActiveSessionProxyManager());
}

// Runs as the plugin library loads; only a client has a proxy manager.
bool Install() {
  if (!vtkSMProxyManager::IsInitialized()) {
    return false;
  }
  vtkSMProxyManager* pm = vtkSMProxyManager::GetProxyManager();
  vtkNew<vtkCallbackCommand> callback;
  callback->SetCallback(SessionChanged);
  pm->AddObserver(vtkSMProxyManager::ActiveSessionChanged, callback);
  Watch(pm->GetActiveSessionProxyManager());
  return true;
}

const bool installed = Install();

} // namespace
