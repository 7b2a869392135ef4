#include "core/synth/renderer.hpp"

#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCamera.h>
#include <vtkFloatArray.h>
#include <vtkGLTFImporter.h>
#include <vtkImageData.h>
#include <vtkLight.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkOBJImporter.h>
#include <vtkPLYReader.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTexture.h>
#include <vtkUnsignedCharArray.h>

#include "core/common/error.hpp"
#include "core/synth/colour.hpp"
#include "core/synth/x_display.hpp"

namespace prism3d::synth {
namespace {

vtkSmartPointer<vtkTexture> make_vtk_texture(const TextureImage& t) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(t.width, t.height, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<unsigned char*>(img->GetScalarPointer());
  std::copy(t.rgb.begin(), t.rgb.end(), dst);
  auto tex = vtkSmartPointer<vtkTexture>::New();
  tex->SetInputData(img);
  // Trilinear mipmapping plus anisotropy: minified textures at grazing angles must not alias.
  tex->InterpolateOn();
  tex->MipmapOn();
  tex->SetMaximumAnisotropicFiltering(8);
  tex->RepeatOn();
  tex->EdgeClampOff();
  return tex;
}

void make_unlit(vtkProperty* p) {
  p->SetLighting(false);
  p->SetAmbient(0.0);
  p->SetDiffuse(1.0);
  p->SetSpecular(0.0);
  p->SetColor(1, 1, 1);
}

}  // namespace

struct SceneRenderer::Impl {
  // Declared first so it is closed last, after VTK released the window that draws through it.
  std::unique_ptr<XDisplay> display;
  int width = 0, height = 0, ss = 1;
  double near_clip = 0.05, far_clip = 100;
  vtkSmartPointer<vtkRenderWindow> window;
  vtkSmartPointer<vtkRenderer> renderer;
  vtkSmartPointer<vtkCamera> camera;
  vtkSmartPointer<vtkMatrix4x4> projection;
  ~Impl() {
    if (window) window->Finalize();  // its GL context lives on `display`
  }
};

void SceneRenderer::require_display() {
  const char* d = std::getenv("DISPLAY");
  if (!d || !*d)
    throw Error(
        "synth: no X display (DISPLAY is unset) and Debian's VTK renders only through X; run under "
        "xvfb-run -a -s \"-screen 0 1280x800x24\" prism3d synth ...");
}

SceneRenderer::SceneRenderer(const Scene& scene, int width, int height, int supersample)
    : impl_(std::make_unique<Impl>()) {
  require_display();
  if (width < 8 || height < 8 || supersample < 1 || supersample > 4)
    throw Error("synth: image size must be at least 8x8 and supersampling 1..4");
  auto& m = *impl_;
  m.width = width;
  m.height = height;
  m.ss = supersample;
  m.near_clip = scene.near_clip;
  m.far_clip = scene.far_clip;
  m.display = std::make_unique<XDisplay>();
  m.window = vtkSmartPointer<vtkRenderWindow>::New();
  m.window->SetDisplayId(m.display->handle());  // VTK would otherwise open (and abort on) its own
  m.window->SetOffScreenRendering(1);
  m.window->SetMultiSamples(0);  // supersampling in linear light instead (deterministic)
  m.window->SetSize(width * supersample, height * supersample);
  m.renderer = vtkSmartPointer<vtkRenderer>::New();
  m.renderer->SetBackground(scene.background.x(), scene.background.y(), scene.background.z());
  m.window->AddRenderer(m.renderer);
  m.camera = vtkSmartPointer<vtkCamera>::New();
  m.renderer->SetActiveCamera(m.camera);
  m.projection = vtkSmartPointer<vtkMatrix4x4>::New();

  if (scene.mesh_file.empty()) {
    m.renderer->AutomaticLightCreationOff();
    std::vector<vtkSmartPointer<vtkTexture>> textures;
    for (const auto& t : scene.textures) textures.push_back(make_vtk_texture(t));
    for (const auto& obj : scene.objects) {
      vtkNew<vtkPolyDataMapper> mapper;
      mapper->SetInputData(obj.mesh);
      mapper->ScalarVisibilityOff();
      vtkNew<vtkActor> actor;
      actor->SetMapper(mapper);
      if (obj.texture >= 0) actor->SetTexture(textures.at(obj.texture));
      if (scene.unlit) make_unlit(actor->GetProperty());
      m.renderer->AddActor(actor);
    }
  } else {
    const auto& f = scene.mesh_file;
    if (!std::filesystem::exists(f)) throw Error(f.string() + ": mesh file not found");
    std::string ext = f.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".ply") {
      vtkNew<vtkPLYReader> reader;
      reader->SetFileName(f.string().c_str());
      reader->Update();
      vtkPolyData* pd = reader->GetOutput();
      if (!pd || pd->GetNumberOfCells() == 0) throw Error(f.string() + ": not a readable PLY mesh with faces");
      vtkNew<vtkPolyDataMapper> mapper;
      mapper->SetInputData(pd);
      vtkNew<vtkActor> actor;
      actor->SetMapper(mapper);
      m.renderer->AddActor(actor);
    } else if (ext == ".obj") {
      vtkNew<vtkOBJImporter> imp;
      imp->SetFileName(f.string().c_str());
      auto mtl = f;
      mtl.replace_extension(".mtl");
      if (std::filesystem::exists(mtl)) imp->SetFileNameMTL(mtl.string().c_str());
      imp->SetTexturePath(f.parent_path().string().c_str());
      imp->SetRenderWindow(m.window);
      imp->Update();
    } else if (ext == ".gltf" || ext == ".glb") {
      vtkNew<vtkGLTFImporter> imp;
      imp->SetFileName(f.string().c_str());
      imp->SetRenderWindow(m.window);
      imp->Update();
    } else {
      throw Error(f.string() + ": unsupported mesh format '" + ext + "' (expected .obj, .ply, .gltf, .glb)");
    }
    if (m.renderer->GetActors()->GetNumberOfItems() == 0)
      throw Error(f.string() + ": the mesh could not be imported (no geometry)");
    // Fixed scene lights, no headlight: shading must not change with the viewpoint.
    m.renderer->AutomaticLightCreationOff();
    m.renderer->RemoveAllLights();
    const double dirs[3][3] = {{1, 0.6, 1.5}, {-1, -0.8, 0.7}, {0.2, -1, -0.4}};
    const double intens[3] = {0.75, 0.45, 0.25};
    for (int i = 0; i < 3; ++i) {
      vtkNew<vtkLight> light;
      light->SetLightTypeToSceneLight();
      light->SetPositional(false);
      light->SetPosition(dirs[i]);
      light->SetFocalPoint(0, 0, 0);
      light->SetIntensity(intens[i]);
      m.renderer->AddLight(light);
    }
    vtkActorCollection* actors = m.renderer->GetActors();
    actors->InitTraversal();
    while (vtkActor* a = actors->GetNextActor()) a->GetProperty()->SetAmbient(0.25);
  }
}

SceneRenderer::~SceneRenderer() = default;

int SceneRenderer::x_connection_retries() const { return impl_->display->retries(); }

void SceneRenderer::set_clip_range(double near_clip, double far_clip) {
  if (!(near_clip > 0 && far_clip > near_clip)) throw Error("synth: invalid clip range");
  impl_->near_clip = near_clip;
  impl_->far_clip = far_clip;
}

std::array<double, 6> SceneRenderer::bounds() const {
  std::array<double, 6> b{};
  impl_->renderer->ComputeVisiblePropBounds(b.data());
  return b;
}

RenderedFrame SceneRenderer::render(const Intrinsics& K, const Eigen::Isometry3d& c2w, bool with_depth) {
  auto& m = *impl_;
  if (K.width != m.width || K.height != m.height) throw Error("synth: intrinsics size differs from the renderer's");
  const int s = m.ss, W = m.width * s, H = m.height * s;
  const Eigen::Vector3d c = c2w.translation(), fwd = c2w.linear().col(2), down = c2w.linear().col(1);
  m.camera->SetPosition(c.data());
  const Eigen::Vector3d fp = c + fwd;
  m.camera->SetFocalPoint(fp.data());
  m.camera->SetViewUp((-down).eval().data());
  // OpenGL eye space (x right, y up, looking down -z) to clip space for the pinhole K: with
  // X = xe, Y = -ye, Z = -ze, u = fx X/Z + cx maps to x_ndc = 2u/W - 1, v to y_ndc = 1 - 2v/H.
  const double fx = K.fx * s, fy = K.fy * s, cx = K.cx * s, cy = K.cy * s;
  const double n = m.near_clip, f = m.far_clip;
  const double P[16] = {2 * fx / W,
                        0,
                        1 - 2 * cx / W,
                        0,  //
                        0,
                        2 * fy / H,
                        2 * cy / H - 1,
                        0,  //
                        0,
                        0,
                        -(f + n) / (f - n),
                        -2 * f * n / (f - n),  //
                        0,
                        0,
                        -1,
                        0};
  m.projection->DeepCopy(P);
  m.camera->SetExplicitProjectionTransformMatrix(m.projection);
  m.camera->UseExplicitProjectionTransformMatrixOn();
  m.window->Render();

  vtkNew<vtkUnsignedCharArray> px;
  m.window->GetPixelData(0, 0, W - 1, H - 1, 0, px, 0);
  if (px->GetNumberOfTuples() != static_cast<vtkIdType>(W) * H)
    throw Error("synth: the render window returned no pixels");
  const int comps = px->GetNumberOfComponents();
  io::Image hi;
  hi.width = W;
  hi.height = H;
  hi.data.resize(static_cast<size_t>(W) * H * 3);
  static const auto lut = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = srgb_to_linear(i / 255.0f);
    return t;
  }();
  const unsigned char* src = px->GetPointer(0);
  for (int y = 0; y < H; ++y) {
    const unsigned char* row = src + static_cast<size_t>(H - 1 - y) * W * comps;  // GL rows go up
    float* dst = hi.pixel(0, y);
    for (int x = 0; x < W; ++x)
      for (int k = 0; k < 3; ++k) dst[3 * x + k] = lut[row[x * comps + k]];
  }
  RenderedFrame out;
  out.linear = downsample_box(hi, s);
  if (with_depth) {
    vtkNew<vtkFloatArray> z;
    m.window->GetZbufferData(0, 0, W - 1, H - 1, z);
    out.depth.assign(static_cast<size_t>(m.width) * m.height, std::numeric_limits<float>::infinity());
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const float zb = z->GetValue(static_cast<vtkIdType>(H - 1 - y) * W + x);
        if (zb >= 1.0f) continue;
        const double zn = 2.0 * zb - 1.0;
        const double d = 2 * f * n / ((f + n) - zn * (f - n));
        float& o = out.depth[static_cast<size_t>(y / s) * m.width + x / s];
        o = std::min(o, static_cast<float>(d));
      }
  }
  return out;
}

}  // namespace prism3d::synth
