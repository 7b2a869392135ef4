#include "core/synth/mesh_builder.hpp"

#include <cmath>

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

namespace prism3d::synth {

int MeshBuilder::add(const Eigen::Vector3d& p, double u, double v) {
  points_.push_back(p);
  uv_.emplace_back(u, v);
  return static_cast<int>(points_.size()) - 1;
}

MeshBuilder& MeshBuilder::quad(const Eigen::Vector3d& o, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                               double tile) {
  const double su = e1.norm() / tile, sv = e2.norm() / tile;
  // Subdivided so that long thin surfaces keep well-shaped triangles for point sampling.
  const int nu = std::max(1, static_cast<int>(std::ceil(e1.norm() / 1.0)));
  const int nv = std::max(1, static_cast<int>(std::ceil(e2.norm() / 1.0)));
  const int base = static_cast<int>(points_.size());
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const double a = double(i) / nu, b = double(j) / nv;
      add(o + a * e1 + b * e2, a * su, b * sv);
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int p00 = base + j * (nu + 1) + i, p10 = p00 + 1, p01 = p00 + nu + 1, p11 = p01 + 1;
      tris_.push_back({p00, p10, p11});
      tris_.push_back({p00, p11, p01});
    }
  return *this;
}

MeshBuilder& MeshBuilder::box(const Eigen::Vector3d& m, const Eigen::Vector3d& s, double tile) {
  const Eigen::Vector3d X(s.x(), 0, 0), Y(0, s.y(), 0), Z(0, 0, s.z());
  quad(m, Y, Z, tile);      // -x
  quad(m + X, Z, Y, tile);  // +x
  quad(m, Z, X, tile);      // -y
  quad(m + Y, X, Z, tile);  // +y
  quad(m, X, Y, tile);      // bottom
  quad(m + Z, Y, X, tile);  // top
  return *this;
}

MeshBuilder& MeshBuilder::cylinder(const Eigen::Vector3d& base, double r, double h, double tile, int seg, bool caps) {
  const double circ = 2 * M_PI * r;
  const int b0 = static_cast<int>(points_.size());
  for (int i = 0; i <= seg; ++i) {
    const double a = 2 * M_PI * i / seg;
    const Eigen::Vector3d d(std::cos(a), std::sin(a), 0);
    add(base + r * d, double(i) / seg * std::max(1.0, std::round(circ / tile)), 0);
    add(base + r * d + Eigen::Vector3d(0, 0, h), double(i) / seg * std::max(1.0, std::round(circ / tile)), h / tile);
  }
  for (int i = 0; i < seg; ++i) {
    const int a = b0 + 2 * i, b = a + 1, c = a + 2, d = a + 3;
    tris_.push_back({a, c, d});
    tris_.push_back({a, d, b});
  }
  for (int cap = 0; caps && cap < 2; ++cap) {
    const Eigen::Vector3d cz = base + Eigen::Vector3d(0, 0, cap ? h : 0);
    const int c = add(cz, 0.5 * r / tile, 0.5 * r / tile);
    const int first = static_cast<int>(points_.size());
    for (int i = 0; i <= seg; ++i) {
      const double a = 2 * M_PI * i / seg;
      add(cz + r * Eigen::Vector3d(std::cos(a), std::sin(a), 0), (0.5 + 0.5 * std::cos(a)) * r / tile,
          (0.5 + 0.5 * std::sin(a)) * r / tile);
    }
    for (int i = 0; i < seg; ++i) tris_.push_back({c, first + i, first + i + 1});
  }
  return *this;
}

MeshBuilder& MeshBuilder::ellipsoid(const Eigen::Vector3d& c, const Eigen::Vector3d& r, double rep, int seg) {
  const int rings = seg / 2;
  const int b0 = static_cast<int>(points_.size());
  for (int j = 0; j <= rings; ++j) {
    const double th = M_PI * j / rings;
    for (int i = 0; i <= seg; ++i) {
      const double ph = 2 * M_PI * i / seg;
      const Eigen::Vector3d d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      add(c + d.cwiseProduct(r), rep * i / seg, 0.5 * rep * j / rings);
    }
  }
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < seg; ++i) {
      const int p00 = b0 + j * (seg + 1) + i, p10 = p00 + 1, p01 = p00 + seg + 1, p11 = p01 + 1;
      if (j > 0) tris_.push_back({p00, p10, p11});
      if (j < rings - 1) tris_.push_back({p00, p11, p01});
    }
  return *this;
}

MeshBuilder& MeshBuilder::scale_uv(double s) {
  for (auto& t : uv_) t *= s;
  return *this;
}

vtkSmartPointer<vtkPolyData> MeshBuilder::build() const {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkFloatArray> tc;
  tc->SetNumberOfComponents(2);
  tc->SetName("TCoords");
  for (size_t i = 0; i < points_.size(); ++i) {
    pts->InsertNextPoint(points_[i].data());
    tc->InsertNextTuple2(uv_[i].x(), uv_[i].y());
  }
  vtkNew<vtkCellArray> cells;
  for (const auto& t : tris_) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    cells->InsertNextCell(3, ids);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetPolys(cells);
  pd->GetPointData()->SetTCoords(tc);
  return pd;
}

}  // namespace prism3d::synth
