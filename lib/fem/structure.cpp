#include "fem/structure.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/error.hpp"

namespace mpsfem::fem {

template <int dim>
struct Structure<dim>::ElementData {
  const ReferenceElement* ref = nullptr;
  std::vector<Gradients> dNdX;        // per Gauss point: num_nodes x dim, reference gradients
  std::vector<double> dV;             // per Gauss point: weight x |det J0| (x thickness in 2D)
  std::vector<int> slots;             // local (ndof x ndof, column-major) -> CSR value, -1 if fixed
  Vec<dim> lo, hi;                    // reference bounding box, for point location
};

template <int dim>
struct Structure<dim>::Solver {
  // CHOLMOD chooses supernodal or simplicial itself; the pattern is analysed once.
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
  Eigen::SparseMatrix<double> K;  // effective matrix, pattern of M_
  double factored_dt = -1;        // dt of the current dynamic factorization, -1 if none
};

namespace {

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

}  // namespace

template <int dim>
std::string symmetry_plane_problem(const Mesh<dim>& mesh, const SymmetryPlane& plane) {
  if (plane.component < 0 || plane.component >= dim)
    return "component " + std::to_string(plane.component) + " does not exist in " + std::to_string(dim) + "D";
  const auto it = mesh.facet_groups.find(plane.group);
  if (it == mesh.facet_groups.end())
    return mesh.node_groups.count(plane.group) ? "physical group '" + plane.group + "' has no " + std::to_string(dim - 1) +
                                                     "D boundary facets (a symmetry plane is a face group)"
                                               : "no physical group named '" + plane.group + "'";
  const char axis = "xyz"[plane.component];
  for (const auto& f : it->second) {
    Vec<dim> lo = mesh.nodes[f.nodes.front()], hi = lo;
    for (int n : f.nodes) lo = lo.cwiseMin(mesh.nodes[n]), hi = hi.cwiseMax(mesh.nodes[n]);
    // A facet normal to the axis has one coordinate along it; 1e-9 of its size is round-off in gmsh's nodes.
    if (hi[plane.component] - lo[plane.component] > 1e-9 * (hi - lo).maxCoeff())
      return "a facet of '" + plane.group + "' is not normal to " + axis + " (its nodes span " + axis + " = " +
             fmt(lo[plane.component]) + " .. " + fmt(hi[plane.component]) + ")";
  }
  return {};
}

template <int dim>
Structure<dim>::Structure(Mesh<dim> mesh, const StVenantKirchhoff& material, const StructureOptions<dim>& options)
    : mesh_(std::move(mesh)), material_(material), options_(options) {
  if (!(material_.young > 0) || !(material_.density > 0) || !(material_.poisson > -1 && material_.poisson < 0.5))
    throw InputError(mesh_.source, "material", "need E > 0, rho > 0 and -1 < nu < 0.5");
  if (dim == 2 && !(options_.thickness > 0)) throw InputError(mesh_.source, "thickness", "must be positive");
  lambda_ = material_.effective_lambda(dim, options_.plane_model);
  mu_ = material_.mu();
  const int n = num_dofs();
  u_ = v_ = a_ = nodal_external_ = body_force_ = Eigen::VectorXd::Zero(n);
  fixed_.assign(n, 0);
  for (const auto& group : options_.clamps) {
    auto it = mesh_.node_groups.find(group);
    if (it == mesh_.node_groups.end())
      throw InputError(mesh_.source, "clamps", "no physical group named '" + group + "'");
    for (int node : it->second)
      for (int d = 0; d < dim; ++d) fixed_[dim * node + d] = 1;
  }
  for (const auto& plane : options_.symmetry_planes) {
    if (const std::string problem = symmetry_plane_problem(mesh_, plane); !problem.empty())
      throw InputError(mesh_.source, "symmetry_planes", problem);
    for (int node : mesh_.node_groups.at(plane.group)) fixed_[dim * node + plane.component] = 1;
  }
  set_up_elements();
}

template <int dim> Structure<dim>::~Structure() = default;
template <int dim> Structure<dim>::Structure(Structure&&) noexcept = default;
template <int dim> Structure<dim>& Structure<dim>::operator=(Structure&&) noexcept = default;

template <int dim>
std::string Structure<dim>::element_name(int e) const {
  std::string s = "element " + std::to_string(e);
  if (e < static_cast<int>(mesh_.element_tags.size())) s += " (gmsh tag " + std::to_string(mesh_.element_tags[e]) + ")";
  return s;
}

template <int dim>
void Structure<dim>::set_up_elements() {
  const double depth = dim == 2 ? options_.thickness : 1.0;
  elements_.resize(mesh_.num_elements());
  gravity_force_ = Eigen::VectorXd::Zero(num_dofs());
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    ElementData& el = elements_[e];
    el.ref = &ReferenceElement::get(mesh_.element_types[e], options_.rule_degree);
    if (el.ref->dim() != dim) throw InputError(mesh_.source, "", element_name(e) + " is not " + std::to_string(dim) + "D");
    const auto& conn = mesh_.element_nodes[e];
    const int nn = el.ref->num_nodes();
    Eigen::MatrixXd Xe(nn, dim);
    for (int i = 0; i < nn; ++i) Xe.row(i) = mesh_.nodes[conn[i]].transpose();
    el.lo = Xe.colwise().minCoeff().transpose();
    el.hi = Xe.colwise().maxCoeff().transpose();
    int sign = 0;
    for (int q = 0; q < el.ref->num_points(); ++q) {
      const Mat<dim> J0 = Xe.transpose() * el.ref->dN(q);  // dX/dxi
      const double det = J0.determinant();
      // Orientation is irrelevant (gradients use J0^-1, volumes |det|); a sign change inside one
      // element, or a zero, means a folded element.
      const int s = det > 0 ? 1 : (det < 0 ? -1 : 0);
      if (s == 0 || (sign != 0 && s != sign) || !std::isfinite(det))
        throw InputError(mesh_.source, "", element_name(e) + " is degenerate or folded (det J0 = " + fmt(det) + ")");
      sign = s;
      el.dNdX.push_back(el.ref->dN(q) * J0.inverse());
      el.dV.push_back(el.ref->weight(q) * std::abs(det) * depth);
      const Eigen::VectorXd& N = el.ref->N(q);
      for (int i = 0; i < nn; ++i)
        gravity_force_.template segment<dim>(dim * conn[i]) += material_.density * N[i] * el.dV.back() * options_.gravity;
    }
  }
}

template <int dim>
int Structure<dim>::num_free_dofs() {
  ensure_system();
  return static_cast<int>(free_dofs_.size());
}

template <int dim>
void Structure<dim>::ensure_system() {
  if (system_ready_) return;
  const int n = num_dofs();
  free_index_.assign(n, -1);
  free_dofs_.clear();
  for (int i = 0; i < n; ++i)
    if (!fixed_[i]) {
      free_index_[i] = static_cast<int>(free_dofs_.size());
      free_dofs_.push_back(i);
    }
  const int nf = static_cast<int>(free_dofs_.size());
  if (nf == 0) throw InputError(mesh_.source, "clamps", "every dof is fixed");

  // Pattern: all free-free couplings of each element (mass, stiffness and damping share it).
  std::vector<Eigen::Triplet<double>> pattern;
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    const auto& conn = mesh_.element_nodes[e];
    for (int I : conn)
      for (int J : conn)
        for (int i = 0; i < dim; ++i)
          for (int k = 0; k < dim; ++k) {
            const int r = free_index_[dim * I + i], c = free_index_[dim * J + k];
            if (r >= 0 && c >= 0) pattern.emplace_back(r, c, 0.0);
          }
  }
  Eigen::SparseMatrix<double> P(nf, nf);
  P.setFromTriplets(pattern.begin(), pattern.end());
  P.makeCompressed();
  pattern_nonzeros_ = static_cast<std::size_t>(P.nonZeros());
  auto slot_of = [&](int r, int c) {
    const int* begin = P.innerIndexPtr() + P.outerIndexPtr()[c];
    const int* end = P.innerIndexPtr() + P.outerIndexPtr()[c + 1];
    return static_cast<int>(std::lower_bound(begin, end, r) - P.innerIndexPtr());
  };
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    const auto& conn = mesh_.element_nodes[e];
    const int nd = dim * static_cast<int>(conn.size());
    auto& slots = elements_[e].slots;
    slots.assign(nd * nd, -1);
    for (int b = 0; b < nd; ++b)
      for (int a = 0; a < nd; ++a) {
        const int r = free_index_[dim * conn[a / dim] + a % dim], c = free_index_[dim * conn[b / dim] + b % dim];
        if (r >= 0 && c >= 0) slots[a + nd * b] = slot_of(r, c);
      }
  }

  // Mass: consistent, or HRZ-lumped (diagonal scaled to the element mass: never zero or negative).
  std::vector<double> mvals(P.nonZeros(), 0.0);
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    const ElementData& el = elements_[e];
    const int nn = el.ref->num_nodes(), nd = dim * nn;
    Eigen::MatrixXd Me = Eigen::MatrixXd::Zero(nn, nn);
    for (int q = 0; q < el.ref->num_points(); ++q)
      Me += material_.density * el.dV[q] * el.ref->N(q) * el.ref->N(q).transpose();
    if (options_.lumped_mass) {
      const double total = Me.sum(), diag = Me.diagonal().sum();
      const Eigen::VectorXd d = Me.diagonal() * (total / diag);
      Me = d.asDiagonal();
    }
    for (int J = 0; J < nn; ++J)
      for (int I = 0; I < nn; ++I)
        for (int i = 0; i < dim; ++i) {
          const int s = el.slots[(dim * I + i) + nd * (dim * J + i)];
          if (s >= 0) mvals[s] += Me(I, J);
        }
  }
  M_ = P;
  std::copy(mvals.begin(), mvals.end(), M_.valuePtr());

  Eigen::VectorXd fint;
  std::vector<double> kvals;
  assemble(Eigen::VectorXd::Zero(num_dofs()), fint, &kvals, time_);
  K0_ = P;
  std::copy(kvals.begin(), kvals.end(), K0_.valuePtr());

  solver_ = std::make_unique<Solver>();
  solver_->K = P;
  solver_->llt.analyzePattern(solver_->K);
  system_ready_ = true;
}

template <int dim>
void Structure<dim>::element_kernel(int e, const Eigen::VectorXd& u, Eigen::VectorXd& fe, Eigen::MatrixXd* Ke,
                                    double t, const Eigen::VectorXd* v, double dv_du) const {
  const ElementData& el = elements_[e];
  const auto& conn = mesh_.element_nodes[e];
  const int nn = static_cast<int>(conn.size()), nd = dim * nn;
  Gradients Ue(nn, dim);
  for (int i = 0; i < nn; ++i) Ue.row(i) = u.template segment<dim>(dim * conn[i]).transpose();
  const double tau = v ? options_.kelvin_voigt_time : 0.0;
  Gradients Ve;
  if (tau > 0) {
    Ve.resize(nn, dim);
    for (int i = 0; i < nn; ++i) Ve.row(i) = v->template segment<dim>(dim * conn[i]).transpose();
  }
  // The material part of the tangent: dS/dE, and tau dv/du more through the strain rate.
  const double material = 1 + tau * dv_du;
  fe.setZero(nd);
  if (Ke) Ke->setZero(nd, nd);
  for (int q = 0; q < static_cast<int>(el.dV.size()); ++q) {
    const Gradients& G = el.dNdX[q];
    const Mat<dim> F = Mat<dim>::Identity() + Ue.transpose() * G;  // eq. 13
    const MaterialPointState<dim> mp(F, lambda_, mu_);
    if (!(mp.J > 0) || !std::isfinite(mp.J) || !mp.P.allFinite())
      throw InvertedElement("fem: t = " + fmt(t) + ": " + element_name(e) + ", integration point " +
                            std::to_string(q) + ": det F = " + fmt(mp.J) + " (inverted element or non-finite state)");
    const double dV = el.dV[q];
    Mat<dim> S = mp.S;
    if (tau > 0) {  // Kelvin-Voigt: S += tau C : dE/dt, dE/dt = sym(F^T dF/dt)
      const Mat<dim> Fdot = Ve.transpose() * G;
      const Mat<dim> Edot = 0.5 * (F.transpose() * Fdot + Fdot.transpose() * F);
      S += tau * (lambda_ * Edot.trace() * Mat<dim>::Identity() + 2 * mu_ * Edot);
    }
    const Mat<dim> P = tau > 0 ? Mat<dim>(F * S) : mp.P;
    // f_I = P dN_I/dX (TL internal force, the virtual work of P on grad(delta u))
    for (int I = 0; I < nn; ++I) fe.template segment<dim>(dim * I) += dV * (P * G.row(I).transpose());
    if (!Ke) continue;
    // Material part with C_ABCD = lambda d_AB d_CD + mu (d_AC d_BD + d_AD d_BC) contracted with
    // F_iA dN_I,B and F_kC dN_J,D, plus the geometric part d_ik dN_I . S dN_J (eq. 20).
    // Fixed-size dim x dim blocks: the dynamic-size products were the assembly's bottleneck.
    const Gradients g = G * F.transpose();  // g_Ii = (F dN_I)_i
    const Gradients GS = G * S;
    const double lm = material * lambda_, mm = material * mu_;
    const Mat<dim> muFFt = mm * F * F.transpose();
    for (int J = 0; J < nn; ++J) {
      const Vec<dim> gJ = g.row(J).transpose(), GJ = G.row(J).transpose();
      for (int I = 0; I <= J; ++I) {
        const Vec<dim> gI = g.row(I).transpose();
        Mat<dim> block = lm * gI * gJ.transpose() + mm * gJ * gI.transpose() + G.row(I).dot(GJ) * muFFt;
        block.diagonal().array() += GS.row(I).dot(GJ);
        Ke->template block<dim, dim>(dim * I, dim * J) += dV * block;
      }
    }
  }
  if (Ke)  // the element tangent is symmetric: mirror the upper block triangle
    for (int J = 0; J < nn; ++J)
      for (int I = 0; I < J; ++I)
        Ke->template block<dim, dim>(dim * J, dim * I) = Ke->template block<dim, dim>(dim * I, dim * J).transpose();
}

template <int dim>
void Structure<dim>::assemble(const Eigen::VectorXd& u, Eigen::VectorXd& fint, std::vector<double>* K, double t,
                              const Eigen::VectorXd* v, double dv_du) const {
  const int ne = mesh_.num_elements();
  fe_buffer_.resize(ne);
  if (K) Ke_buffer_.resize(ne);
  std::string error;
  bool inverted = false;
  // Element kernels in parallel into private buffers, then a serial scatter (no atomics).
#ifdef _OPENMP
  const int threads = options_.threads > 0 ? options_.threads : omp_get_max_threads();
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
  for (int e = 0; e < ne; ++e) {
    try {
      element_kernel(e, u, fe_buffer_[e], K ? &Ke_buffer_[e] : nullptr, t, v, dv_du);
    } catch (const std::exception& ex) {
#ifdef _OPENMP
#pragma omp critical(fem_assembly_error)
#endif
      if (error.empty()) error = ex.what(), inverted = dynamic_cast<const InvertedElement*>(&ex) != nullptr;
    }
  }
  if (inverted) throw InvertedElement(error);
  if (!error.empty()) throw NumericalError(error);
  fint.setZero(num_dofs());
  if (K) K->assign(pattern_nonzeros_, 0.0);
  for (int e = 0; e < ne; ++e) {
    const auto& conn = mesh_.element_nodes[e];
    const int nn = static_cast<int>(conn.size()), nd = dim * nn;
    for (int I = 0; I < nn; ++I) fint.template segment<dim>(dim * conn[I]) += fe_buffer_[e].template segment<dim>(dim * I);
    if (!K) continue;
    const auto& slots = elements_[e].slots;
    const double* ke = Ke_buffer_[e].data();
    for (int s = 0; s < nd * nd; ++s)
      if (slots[s] >= 0) (*K)[slots[s]] += ke[s];
  }
}

template <int dim>
Eigen::VectorXd Structure<dim>::external_force() const {
  return gravity_force_ + body_force_ + nodal_external_;
}

template <int dim>
Eigen::VectorXd Structure<dim>::gather_free(const Eigen::VectorXd& full) const {
  Eigen::VectorXd f(free_dofs_.size());
  for (std::size_t k = 0; k < free_dofs_.size(); ++k) f[k] = full[free_dofs_[k]];
  return f;
}

template <int dim>
void Structure<dim>::set_initial_velocity(const VectorField& v0) {
  ensure_system();
  v_.setZero();
  for (int n = 0; n < num_nodes(); ++n) {
    const Vec<dim> v = v0(mesh_.nodes[n]);
    for (int d = 0; d < dim; ++d)
      if (!fixed_[dim * n + d]) v_[dim * n + d] = v[d];
  }
  // Consistent initial acceleration: M a0 = f_ext - f_int(u0, v0) - C v0 on the free dofs.
  Eigen::VectorXd fint;
  assemble(u_, fint, nullptr, time_, &v_);
  const Eigen::VectorXd vf = gather_free(v_);
  const Eigen::VectorXd rhs = gather_free(external_force() - fint) -
                              options_.rayleigh_alpha * (M_ * vf) - options_.rayleigh_beta * (K0_ * vf);
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> mass;
  mass.compute(M_);
  if (mass.info() != Eigen::Success) throw NumericalError("fem: the mass matrix is not positive definite");
  const Eigen::VectorXd af = mass.solve(rhs);
  a_.setZero();
  for (std::size_t k = 0; k < free_dofs_.size(); ++k) a_[free_dofs_[k]] = af[k];
}

template <int dim>
void Structure<dim>::set_body_acceleration(const BodyAcceleration& b) {
  body_force_.setZero(num_dofs());
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    const ElementData& el = elements_[e];
    const auto& conn = mesh_.element_nodes[e];
    const int nn = el.ref->num_nodes();
    for (int q = 0; q < el.ref->num_points(); ++q) {
      const Eigen::VectorXd& N = el.ref->N(q);
      Vec<dim> x = Vec<dim>::Zero(), v = Vec<dim>::Zero();
      for (int i = 0; i < nn; ++i) {
        x += N[i] * (mesh_.nodes[conn[i]] + u_.template segment<dim>(dim * conn[i]));
        v += N[i] * v_.template segment<dim>(dim * conn[i]);
      }
      const Vec<dim> f = material_.density * el.dV[q] * b(x, v);
      for (int i = 0; i < nn; ++i) body_force_.template segment<dim>(dim * conn[i]) += N[i] * f;
    }
  }
}

template <int dim>
void Structure<dim>::set_external_forces(const Eigen::VectorXd& nodal) {
  if (nodal.size() != num_dofs())
    throw std::invalid_argument("fem: external force vector has size " + std::to_string(nodal.size()) +
                                ", expected " + std::to_string(num_dofs()));
  nodal_external_ = nodal;
}

template <int dim>
void Structure<dim>::prescribe_displacement(const std::string& group, const VectorField& u) {
  auto it = mesh_.node_groups.find(group);
  if (it == mesh_.node_groups.end()) throw InputError(mesh_.source, "", "no physical group named '" + group + "'");
  for (int node : it->second) {
    const Vec<dim> value = u(mesh_.nodes[node]);
    for (int d = 0; d < dim; ++d) {
      fixed_[dim * node + d] = 1;
      u_[dim * node + d] = value[d];
      v_[dim * node + d] = a_[dim * node + d] = 0.0;
    }
  }
  system_ready_ = false;
}

template <int dim>
void Structure<dim>::set_displacement(const Eigen::VectorXd& u) {
  if (u.size() != num_dofs()) throw std::invalid_argument("fem: displacement vector of wrong size");
  u_ = u;
}

template <int dim>
void Structure<dim>::restore_state(const State& s) {
  if (s.u.size() != u_.size() || s.v.size() != u_.size() || s.a.size() != u_.size() ||
      s.nodal_external.size() != nodal_external_.size())
    throw std::invalid_argument("fem: restore_state: the state is not of this structure");
  u_ = s.u;
  v_ = s.v;
  a_ = s.a;
  nodal_external_ = s.nodal_external;
  time_ = s.time;
}

template <int dim>
void Structure<dim>::archive(StateArchive& a) {
  ensure_system();  // as the first step would (before a loaded time_: the fresh run builds it at t = 0)
  const std::size_t n = static_cast<std::size_t>(u_.size()), f = static_cast<std::size_t>(nodal_external_.size());
  a.vector("u", u_);
  a.vector("v", v_);
  a.vector("a", a_);
  a.vector("nodal_external", nodal_external_);
  a.expect_size("u", static_cast<std::size_t>(u_.size()), n);
  a.expect_size("v", static_cast<std::size_t>(v_.size()), n);
  a.expect_size("a", static_cast<std::size_t>(a_.size()), n);
  a.expect_size("nodal_external", static_cast<std::size_t>(nodal_external_.size()), f);
  a.value("time", time_);
  // With reuse_tangent, Newton's first iterations of a step use the factorization of an earlier
  // step's tangent: a restart refactors the same matrix, so that it takes the same iterations.
  Solver& k = *solver_;
  a.value("factored_dt", k.factored_dt);
  if (k.factored_dt < 0) return;
  std::vector<double> values(k.K.valuePtr(), k.K.valuePtr() + k.K.nonZeros());
  a.doubles("effective_stiffness", values);
  if (!a.loading()) return;
  a.expect_size("effective_stiffness", values.size(), static_cast<std::size_t>(k.K.nonZeros()));
  std::copy(values.begin(), values.end(), k.K.valuePtr());
  k.llt.factorize(k.K);
  if (k.llt.info() != Eigen::Success)
    throw InputError(a.file(), "structure/effective_stiffness", "not positive definite (a damaged checkpoint?)");
}

template <int dim>
Eigen::VectorXd Structure<dim>::newmark_velocity(const Eigen::VectorXd& u_next, double dt) const {
  const double beta = options_.newmark_beta, gamma = options_.newmark_gamma;
  // the same expressions as in step() (eq. 27 coefficients), so that a trial equal to the
  // step's result gives its velocity to round-off
  const double a0 = 1 / (beta * dt * dt), a2 = 1 / (beta * dt), a3 = 1 / (2 * beta) - 1, a6 = dt * (1 - gamma),
               a7 = gamma * dt;
  const Eigen::VectorXd a = a0 * (u_next - u_) - a2 * v_ - a3 * a_;  // eq. 28
  return v_ + a6 * a_ + a7 * a;                                       // eq. 29
}

template <int dim> StepReport Structure<dim>::step(double dt) { return step_from(dt, nullptr); }

template <int dim> StepReport Structure<dim>::step(double dt, const Eigen::VectorXd& start) {
  if (start.size() != u_.size()) throw std::invalid_argument("fem: Newton start of the wrong size");
  return step_from(dt, &start);
}

template <int dim>
StepReport Structure<dim>::step_from(double dt, const Eigen::VectorXd* start) {
  if (!(dt > 0)) throw std::invalid_argument("fem: time step must be positive");
  ensure_system();
  const double beta = options_.newmark_beta, gamma = options_.newmark_gamma;
  // eq. 27
  const double a0 = 1 / (beta * dt * dt), a1 = gamma / (beta * dt), a2 = 1 / (beta * dt), a3 = 1 / (2 * beta) - 1,
               a6 = dt * (1 - gamma), a7 = gamma * dt;
  const double alpha_m = options_.rayleigh_alpha, beta_k = options_.rayleigh_beta;
  const double t_new = time_ + dt;
  const Eigen::VectorXd un = u_, vn = v_, an = a_;
  const Eigen::VectorXd fext = external_force();
  const Eigen::VectorXd fext_f = gather_free(fext);
  // Predictor: constant acceleration over the step (fixed dofs have v = a = 0 and stay put). Where
  // it inverts an element (an oscillating a_n, e.g. under a staggered coupling's alternating load),
  // Newton starts from constant velocity instead, then from u_n.
  Eigen::VectorXd u = un + dt * vn + 0.5 * dt * dt * an;
  if (start) u = *start;  // fixed dofs: the caller's start holds their prescribed u_n (v = a = 0)
  int predictor = 0;  // 0: constant acceleration (or start), 1: constant velocity, 2: u_n
  Eigen::VectorXd fint;
  std::vector<double> kt;
  double last_increment = -1, last_residual = -1;
  bool slow = false;  // the last correction contracted the residual by less than 10x
  StepReport report;
  report.time = t_new;
  Solver& s = *solver_;
  if (s.factored_dt != dt) s.factored_dt = -1;  // Keff depends on dt through a0, a1
  for (int it = 0;; ++it) {
    const Eigen::VectorXd a = a0 * (u - un) - a2 * vn - a3 * an;  // eq. 28
    const Eigen::VectorXd v = vn + a6 * an + a7 * a;              // eq. 29
    // Full Newton re-forms the tangent every iteration; with reuse_tangent the last factorization is
    // kept while it still contracts the residual >= 10x per iteration.
    const bool new_tangent = !options_.reuse_tangent || s.factored_dt < 0 || slow;
    try {
      assemble(u, fint, new_tangent ? &kt : nullptr, t_new, &v, a1);  // a1 = dv/du (eq. 29 with 28)
    } catch (const InvertedElement&) {
      if (it > 0 || predictor == 2) throw;
      u = ++predictor == 1 ? Eigen::VectorXd(un + dt * vn) : un;
      it = -1;  // Newton starts again from there
      continue;
    }
    const Eigen::VectorXd af = gather_free(a), vf = gather_free(v);
    const Eigen::VectorXd Ma = M_ * af;
    // Undamped: C v is not formed (two sparse products a Newton iteration; in 3D hex27 meshes the
    // products are a visible part of a step)
    const Eigen::VectorXd Cv = alpha_m == 0 && beta_k == 0 ? Eigen::VectorXd::Zero(af.size())
                                                           : Eigen::VectorXd(alpha_m * (M_ * vf) + beta_k * (K0_ * vf));
    const Eigen::VectorXd R = Ma + Cv + gather_free(fint) - fext_f;  // eq. 21 at t + dt
    const double rnorm = R.norm();
    if (!std::isfinite(rnorm))
      throw NumericalError("fem: t = " + fmt(t_new) + ": non-finite Newton residual at iteration " + std::to_string(it));
    const double scale = std::max({fint.norm(), fext.norm(), Ma.norm(), Cv.norm()});
    const double step_size = (u - un).lpNorm<Eigen::Infinity>();
    // From a caller's start, at least one correction: a start within the tolerance would otherwise
    // be returned as it is, so that a sub-iteration's output repeated the last try's to the Newton
    // tolerance (measured: hydrostatic_plate's ci stalled at |r|/|d - d_n| ~ 2e-4 near its rest state).
    const bool converged = (it > 0 || !start) &&
                           (rnorm <= options_.residual_tolerance * scale ||
                            (last_increment >= 0 && last_increment <= options_.increment_tolerance * step_size));
    if (converged) {
      u_ = u;
      v_ = v;
      a_ = a;
      time_ = t_new;
      report.newton_iterations = it;
      report.residual_norm = rnorm;
      return report;
    }
    if (it >= options_.max_newton_iterations)
      throw NumericalError("fem: t = " + fmt(t_new) + ": Newton did not converge in " + std::to_string(it) +
                           " iterations (residual " + fmt(rnorm) + " N, force scale " + fmt(scale) + " N)");
    slow = last_residual >= 0 && rnorm > 0.1 * last_residual;
    last_residual = rnorm;
    if (new_tangent) {
      // eq. 25 with the tangent in place of K: Keff = K_t + a0 M + a1 C
      double* kv = s.K.valuePtr();
      const double* mv = M_.valuePtr();
      const double* k0 = K0_.valuePtr();
      const double cm = a0 + a1 * alpha_m, ck = a1 * beta_k;
      for (Eigen::Index j = 0; j < s.K.nonZeros(); ++j) kv[j] = kt[j] + cm * mv[j] + ck * k0[j];
      s.llt.factorize(s.K);
      if (s.llt.info() != Eigen::Success) {
        s.factored_dt = -1;
        throw NumericalError("fem: t = " + fmt(t_new) + ": effective stiffness not positive definite (CHOLMOD)");
      }
      s.factored_dt = dt;
      ++report.factorizations;
      slow = false;
    }
    const Eigen::VectorXd du = s.llt.solve(-R);
    if (!du.allFinite()) throw NumericalError("fem: t = " + fmt(t_new) + ": non-finite Newton correction");
    for (std::size_t k = 0; k < free_dofs_.size(); ++k) u[free_dofs_[k]] += du[k];
    last_increment = du.lpNorm<Eigen::Infinity>();
  }
}

template <int dim>
StepReport Structure<dim>::solve_static(int increments) {
  ensure_system();
  const Eigen::VectorXd fext_total = external_force();
  Eigen::VectorXd u = u_, fint;
  std::vector<double> kt;
  StepReport report;
  report.time = time_;
  for (int inc = 1; inc <= increments; ++inc) {
    const Eigen::VectorXd fext = fext_total * (double(inc) / increments);
    const Eigen::VectorXd fext_f = gather_free(fext);
    double last_increment = -1;
    for (int it = 0;; ++it) {
      assemble(u, fint, &kt, time_);
      const Eigen::VectorXd R = gather_free(fint) - fext_f;
      const double rnorm = R.norm();
      if (!std::isfinite(rnorm)) throw NumericalError("fem: static solve: non-finite residual");
      const double scale = std::max(fint.norm(), fext.norm());
      const double size = (u - u_).lpNorm<Eigen::Infinity>();
      if (rnorm <= options_.residual_tolerance * scale || rnorm == 0 ||
          (last_increment >= 0 && last_increment <= options_.increment_tolerance * size)) {
        report.newton_iterations += it;
        report.residual_norm = rnorm;
        break;
      }
      if (it >= options_.max_newton_iterations)
        throw NumericalError("fem: static solve, increment " + std::to_string(inc) + ": Newton did not converge (residual " +
                             fmt(rnorm) + " N)");
      Solver& s = *solver_;
      s.factored_dt = -1;  // the static tangent replaces any dynamic factorization
      std::copy(kt.begin(), kt.end(), s.K.valuePtr());
      s.llt.factorize(s.K);
      if (s.llt.info() != Eigen::Success) throw NumericalError("fem: static solve: tangent not positive definite");
      const Eigen::VectorXd du = s.llt.solve(-R);
      for (std::size_t k = 0; k < free_dofs_.size(); ++k) u[free_dofs_[k]] += du[k];
      last_increment = du.lpNorm<Eigen::Infinity>();
    }
  }
  u_ = u;
  return report;
}

template <int dim>
PointLocation Structure<dim>::locate(const Vec<dim>& X) const {
  PointLocation best;
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    const ElementData& el = elements_[e];
    const Vec<dim> margin = 1e-6 * (el.hi - el.lo) + Vec<dim>::Constant(1e-12);
    if (((X - el.lo).array() < -margin.array()).any() || ((el.hi - X).array() < -margin.array()).any()) continue;
    const auto& conn = mesh_.element_nodes[e];
    const int nn = static_cast<int>(conn.size());
    Eigen::MatrixXd Xe(nn, dim);
    for (int i = 0; i < nn; ++i) Xe.row(i) = mesh_.nodes[conn[i]].transpose();
    // Newton on x(xi) = X from the reference centroid.
    Eigen::Vector3d xi = el.ref->centroid();
    Eigen::VectorXd N;
    Eigen::MatrixXd dN;
    for (int k = 0; k < 30; ++k) {
      el.ref->evaluate(xi, N, dN);
      const Vec<dim> r = X - Xe.transpose() * N;
      const Mat<dim> J = Xe.transpose() * dN;
      const Vec<dim> dxi = J.inverse() * r;
      xi.template head<dim>() += dxi;
      if (dxi.norm() < 1e-13) break;
    }
    if (el.ref->contains(xi, 1e-8)) {
      best.element = e;
      best.local = xi;
      return best;
    }
  }
  return best;
}

template <int dim>
Eigen::VectorXd Structure<dim>::shape_functions(const PointLocation& at) const {
  Eigen::VectorXd N;
  Eigen::MatrixXd dN;
  elements_.at(at.element).ref->evaluate(at.local, N, dN);
  return N;
}

template <int dim>
Vec<dim> Structure<dim>::displacement_at(const Vec<dim>& X) const {
  const PointLocation at = locate(X);
  if (at.element < 0) throw std::out_of_range("fem: material point outside the mesh");
  const Eigen::VectorXd N = shape_functions(at);
  Vec<dim> u = Vec<dim>::Zero();
  const auto& conn = mesh_.element_nodes[at.element];
  for (std::size_t i = 0; i < conn.size(); ++i) u += N[i] * displacement(conn[i]);
  return u;
}

template <int dim>
NodalStress Structure<dim>::nodal_stress() const {
  // Each element evaluates its own stress at its nodes; shared nodes take the average.
  NodalStress out;
  out.cauchy.assign(num_nodes(), Eigen::Matrix3d::Zero());
  out.von_mises.assign(num_nodes(), 0.0);
  std::vector<int> count(num_nodes(), 0);
  const double lambda_zz = material_.lambda();
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    const ElementData& el = elements_[e];
    const auto& conn = mesh_.element_nodes[e];
    const int nn = static_cast<int>(conn.size());
    Eigen::MatrixXd Xe(nn, dim), Ue(nn, dim);
    for (int i = 0; i < nn; ++i) {
      Xe.row(i) = mesh_.nodes[conn[i]].transpose();
      Ue.row(i) = displacement(conn[i]).transpose();
    }
    for (int a = 0; a < nn; ++a) {
      const Eigen::MatrixXd& dN = el.ref->dN_at_node(a);
      const Mat<dim> J0 = Xe.transpose() * dN;
      const Eigen::MatrixXd G = dN * J0.inverse();
      const MaterialPointState<dim> mp(Mat<dim>::Identity() + Ue.transpose() * G, lambda_, mu_);
      Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
      s.template topLeftCorner<dim, dim>() = mp.cauchy();
      if (dim == 2 && options_.plane_model == PlaneModel::plane_strain)
        s(2, 2) = lambda_zz * mp.E.trace() / mp.J;  // S_zz = lambda tr(E), F_zz = 1
      out.cauchy[conn[a]] += s;
      ++count[conn[a]];
    }
  }
  for (int n = 0; n < num_nodes(); ++n) {
    if (count[n]) out.cauchy[n] /= count[n];
    const Eigen::Matrix3d dev = out.cauchy[n] - out.cauchy[n].trace() / 3 * Eigen::Matrix3d::Identity();
    out.von_mises[n] = std::sqrt(1.5 * dev.squaredNorm());
  }
  return out;
}

template <int dim>
double Structure<dim>::kinetic_energy() const {
  const_cast<Structure*>(this)->ensure_system();
  const Eigen::VectorXd vf = gather_free(v_);
  return 0.5 * vf.dot(M_ * vf);
}

template <int dim>
double Structure<dim>::strain_energy() const {
  double W = 0;
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    const ElementData& el = elements_[e];
    const auto& conn = mesh_.element_nodes[e];
    Eigen::MatrixXd Ue(conn.size(), dim);
    for (std::size_t i = 0; i < conn.size(); ++i) Ue.row(i) = displacement(conn[i]).transpose();
    for (std::size_t q = 0; q < el.dV.size(); ++q) {
      const MaterialPointState<dim> mp(Mat<dim>::Identity() + Ue.transpose() * el.dNdX[q], lambda_, mu_);
      W += mp.energy_density(lambda_, mu_) * el.dV[q];
    }
  }
  return W;
}

template <int dim>
const std::vector<BoundaryFacet>& Structure<dim>::boundary_facets(const std::string& group) const {
  auto it = mesh_.facet_groups.find(group);
  if (it == mesh_.facet_groups.end())
    throw InputError(mesh_.source, "", "no boundary physical group named '" + group + "'");
  return it->second;
}

template <int dim>
Eigen::VectorXd Structure<dim>::nodal_forces_from_traction(const std::string& group, const Vec<dim>& traction) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(num_dofs());
  const double depth = dim == 2 ? options_.thickness : 1.0;
  for (const BoundaryFacet& facet : boundary_facets(group)) {
    const ReferenceElement& ref = ReferenceElement::get(facet.gmsh_type);
    const int nn = ref.num_nodes();
    Eigen::MatrixXd Xf(nn, dim);
    for (int i = 0; i < nn; ++i) Xf.row(i) = mesh_.nodes[facet.nodes[i]].transpose();
    for (int q = 0; q < ref.num_points(); ++q) {
      const Eigen::MatrixXd T = Xf.transpose() * ref.dN(q);  // dim x (dim-1) tangents
      double measure;
      if constexpr (dim == 2) measure = T.col(0).norm() * depth;
      else measure = Eigen::Vector3d(T.col(0)).cross(Eigen::Vector3d(T.col(1))).norm();
      for (int i = 0; i < nn; ++i)
        f.template segment<dim>(dim * facet.nodes[i]) += ref.N(q)[i] * ref.weight(q) * measure * traction;
    }
  }
  return f;
}

template <int dim>
Eigen::VectorXd Structure<dim>::internal_force() const {
  Eigen::VectorXd f;
  assemble(u_, f, nullptr, time_);
  return f;
}

template <int dim>
Eigen::SparseMatrix<double> Structure<dim>::tangent_stiffness() const {
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd fe;
  Eigen::MatrixXd Ke;
  for (int e = 0; e < mesh_.num_elements(); ++e) {
    element_kernel(e, u_, fe, &Ke, time_);
    const auto& conn = mesh_.element_nodes[e];
    for (int b = 0; b < Ke.cols(); ++b)
      for (int a = 0; a < Ke.rows(); ++a)
        t.emplace_back(dim * conn[a / dim] + a % dim, dim * conn[b / dim] + b % dim, Ke(a, b));
  }
  Eigen::SparseMatrix<double> K(num_dofs(), num_dofs());
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

template class Structure<2>;
template class Structure<3>;
template std::string symmetry_plane_problem<2>(const Mesh<2>&, const SymmetryPlane&);
template std::string symmetry_plane_problem<3>(const Mesh<3>&, const SymmetryPlane&);

}  // namespace mpsfem::fem
