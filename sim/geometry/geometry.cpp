// The free forms as one Embree 3 scene. Embree traverses in float; every candidate it finds
// is intersected again in double and the nearest double hit is kept in the query's own
// context (QueryContext, whose first member is Embree's RTCIntersectContext), so the answer
// is the nearest hit in double whatever order Embree visits the objects in.
//   Quadrics: user geometry. The bounds are the placed canonical box, padded so that float
//   traversal never culls an object the double ray hits; the intersect callback solves in
//   double and lowers Embree's float tfar only to a value rounded up past the double t, so
//   an object whose float t ties with the best one is still visited.
//   Height nets: grid geometry over the world-space samples. The filter callback takes
//   Embree's float hit (u, v over the whole grid give the cell), intersects the triangles of
//   the 3 × 3 cells around it in double, and rejects the float hit when the double ray
//   misses them all.
#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

#include "geometry/shapes.hpp"

namespace texsim {

using geometry_detail::NetHit;
using geometry_detail::Placed;

namespace {

// One free form as Embree sees it (its geometry ID is its index in Impl::entries).
struct Entry {
    int object = -1; // index into Scene::objects
    Object shape;    // a copy: the scene need not outlive the Geometry
    Placed placed{Placement{}};
    float lower[3] = {0, 0, 0}, upper[3] = {0, 0, 0}; // quadrics: padded world bounds
    std::vector<glm::dvec3> sample_normals;           // height nets
};

// The best double-precision candidate so far. Standard layout, so that Embree's context
// pointer, which points at the first member, converts back to the whole.
struct QueryContext {
    RTCIntersectContext rtc;
    const Ray* ray;    // world space
    double best_t;     // starts at ray->t_max
    int best_entry;    // −1: none yet
    glm::dvec3 normal; // object-space unit geometric normal
    int face, cell;    // as in Hit
    int net_i, net_j;  // height nets: the hit triangle, for the shading normal
    int net_upper;
    double net_b1, net_b2;
};
static_assert(std::is_standard_layout_v<QueryContext>);

QueryContext* query_of(const RTCIntersectContext* c) {
    // The context Embree hands back is the one passed to rtcIntersect1, which is a
    // QueryContext (not const) in Geometry::intersect.
    return reinterpret_cast<QueryContext*>(const_cast<RTCIntersectContext*>(c));
}

Ray ray_in_object(const Entry& e, const Ray& world, double t_max) {
    Ray r;
    r.origin = e.placed.point_to_object(world.origin);
    r.dir = e.placed.dir_to_object(world.dir);
    r.t_min = world.t_min;
    r.t_max = t_max;
    return r;
}

// A float at least `t` and a few ulps beyond, for Embree's tfar.
float float_above(double t) {
    const double widened = t + std::abs(t) * 0x1p-18;
    float f = static_cast<float>(widened);
    if (static_cast<double>(f) < widened) f = std::nextafter(f, INFINITY);
    return f;
}

float float_below(double t) {
    float f = static_cast<float>(t);
    if (static_cast<double>(f) > t) f = std::nextafter(f, -INFINITY);
    return f;
}

void quadric_bounds(const RTCBoundsFunctionArguments* args) {
    const Entry& e = *static_cast<const Entry*>(args->geometryUserPtr);
    RTCBounds* b = args->bounds_o;
    b->lower_x = e.lower[0], b->lower_y = e.lower[1], b->lower_z = e.lower[2];
    b->upper_x = e.upper[0], b->upper_y = e.upper[1], b->upper_z = e.upper[2];
}

void quadric_intersect(const RTCIntersectFunctionNArguments* args) {
    if (args->N != 1 || !args->valid[0]) return; // only rtcIntersect1 is used
    QueryContext* q = query_of(args->context);
    const Entry& e = *static_cast<const Entry*>(args->geometryUserPtr);
    const auto h = intersect_object_space(e.shape, ray_in_object(e, *q->ray, q->best_t));
    if (!h) return;
    q->best_t = h->t;
    q->best_entry = static_cast<int>(args->geomID);
    q->normal = h->normal;
    q->face = h->face, q->cell = -1;
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, 1);
    RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, 1);
    const float tf = float_above(h->t);
    if (tf > RTCRayN_tfar(ray, 1, 0)) return; // Embree already holds a nearer float hit
    RTCRayN_tfar(ray, 1, 0) = tf;
    const glm::dvec3 n = e.placed.normal_to_world(h->normal);
    RTCHitN_Ng_x(hit, 1, 0) = static_cast<float>(n.x);
    RTCHitN_Ng_y(hit, 1, 0) = static_cast<float>(n.y);
    RTCHitN_Ng_z(hit, 1, 0) = static_cast<float>(n.z);
    RTCHitN_u(hit, 1, 0) = 0, RTCHitN_v(hit, 1, 0) = 0;
    RTCHitN_primID(hit, 1, 0) = args->primID;
    RTCHitN_geomID(hit, 1, 0) = args->geomID;
    RTCHitN_instID(hit, 1, 0, 0) = q->rtc.instID[0];
}

void net_filter(const RTCFilterFunctionNArguments* args) {
    if (args->N != 1 || args->valid[0] == 0) return;
    QueryContext* q = query_of(args->context);
    const Entry& e = *static_cast<const Entry*>(args->geometryUserPtr);
    const HeightField& f = e.shape.heights;
    const unsigned geom = RTCHitN_geomID(args->hit, 1, 0);
    const double gu = RTCHitN_u(args->hit, 1, 0) * static_cast<double>(f.width - 1);
    const double gv = RTCHitN_v(args->hit, 1, 0) * static_cast<double>(f.height - 1);
    const int i = std::isfinite(gu) ? static_cast<int>(std::floor(gu)) : 0;
    const int j = std::isfinite(gv) ? static_cast<int>(std::floor(gv)) : 0;
    const auto h = geometry_detail::intersect_net_cells(f, ray_in_object(e, *q->ray, q->ray->t_max),
                                                        i - 1, i + 1, j - 1, j + 1);
    if (!h) {
        args->valid[0] = 0; // the float ray's hit, which the double ray does not have
        return;
    }
    if (h->t >= q->best_t) return;
    q->best_t = h->t;
    q->best_entry = static_cast<int>(geom);
    q->normal = h->normal;
    q->face = -1, q->cell = h->j * (f.width - 1) + h->i;
    q->net_i = h->i, q->net_j = h->j, q->net_upper = h->upper ? 1 : 0;
    q->net_b1 = h->b1, q->net_b2 = h->b2;
}

const char* error_name(RTCError code) {
    switch (code) {
    case RTC_ERROR_NONE:
        return "none";
    case RTC_ERROR_UNKNOWN:
        return "unknown";
    case RTC_ERROR_INVALID_ARGUMENT:
        return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
        return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
        return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
        return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
        return "cancelled";
    }
    return "?";
}

} // namespace

struct Geometry::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<Entry> entries;
    // Embree reports errors through a callback that must not throw; the first one is kept
    // here and thrown by the next call into Geometry.
    std::atomic<bool> failed{false};
    std::mutex error_mutex;
    std::string error;

    static void on_error(void* self, RTCError code, const char* what) {
        auto* impl = static_cast<Impl*>(self);
        const std::lock_guard<std::mutex> lock(impl->error_mutex);
        if (impl->failed.load()) return;
        impl->error =
            std::string("Embree error (") + error_name(code) + "): " + (what ? what : "no message");
        impl->failed.store(true);
    }
    void throw_if_failed() {
        if (!failed.load()) return;
        const std::lock_guard<std::mutex> lock(error_mutex);
        throw std::runtime_error(error);
    }

    void add_quadric(unsigned id);
    void add_net(unsigned id);
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

void Geometry::Impl::add_quadric(unsigned id) {
    Entry& e = entries[id];
    // The placed canonical box: its eight corners in world space, then a pad of 1e-3 of the
    // box's size plus 1e-5 of its distance from the origin — far more than float traversal
    // loses for rays that start within 1e3 box sizes.
    const auto box = geometry_detail::canonical_bounds(e.shape);
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (int c = 0; c < 8; ++c) {
        const glm::dvec3 p((c & 1) ? box.hi.x : box.lo.x, (c & 2) ? box.hi.y : box.lo.y,
                           (c & 4) ? box.hi.z : box.lo.z);
        const glm::dvec3 w = e.placed.point_to_world(p);
        lo = glm::min(lo, w), hi = glm::max(hi, w);
    }
    const double size = glm::length(hi - lo);
    const double far = std::max(glm::length(lo), glm::length(hi));
    const double pad = 1e-3 * size + 1e-5 * far;
    for (int k = 0; k < 3; ++k) {
        e.lower[k] = float_below(lo[k] - pad);
        e.upper[k] = float_above(hi[k] + pad);
    }
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, 1);
    rtcSetGeometryUserData(g, &e);
    rtcSetGeometryBoundsFunction(g, quadric_bounds, nullptr);
    rtcSetGeometryIntersectFunction(g, quadric_intersect);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(scene, g, id);
    rtcReleaseGeometry(g);
}

void Geometry::Impl::add_net(unsigned id) {
    Entry& e = entries[id];
    const HeightField& f = e.shape.heights;
    if (f.width < 2 || f.height < 2 || f.width > 32767 || f.height > 32767 ||
        f.z.size() != static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height))
        throw std::invalid_argument("Geometry: object " + std::to_string(e.object) +
                                    ": a height net needs 2 … 32767 samples a side and "
                                    "width·height heights");
    e.sample_normals = geometry_detail::net_sample_normals(f);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_GRID);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), f.z.size()));
    auto* grid = static_cast<RTCGrid*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID, sizeof(RTCGrid), 1));
    if (!v || !grid) {
        rtcReleaseGeometry(g);
        throw_if_failed();
        throw std::runtime_error("Embree: no buffer for a height net");
    }
    for (int j = 0; j < f.height; ++j) {
        for (int i = 0; i < f.width; ++i) {
            const glm::dvec3 w = e.placed.point_to_world(geometry_detail::net_sample(f, i, j));
            float* p = v + 3 * (static_cast<std::size_t>(j) * f.width + i);
            p[0] = static_cast<float>(w.x), p[1] = static_cast<float>(w.y),
            p[2] = static_cast<float>(w.z);
        }
    }
    grid->startVertexID = 0;
    grid->stride = static_cast<unsigned>(f.width);
    grid->width = static_cast<unsigned short>(f.width);
    grid->height = static_cast<unsigned short>(f.height);
    rtcSetGeometryUserData(g, &e);
    rtcSetGeometryIntersectFilterFunction(g, net_filter);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(scene, g, id);
    rtcReleaseGeometry(g);
}

Geometry::Geometry(const Scene& scene) : impl_(std::make_unique<Impl>()) {
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
        const Object& o = scene.objects[k];
        if (!is_free_form(o.kind)) continue;
        Entry e;
        e.object = static_cast<int>(k);
        e.shape = o;
        e.placed = Placed(o.placement);
        impl_->entries.push_back(std::move(e));
    }
    if (impl_->entries.empty()) return; // plane-only scene: no Embree at all
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device)
        throw std::runtime_error(std::string("Embree: no device (") +
                                 error_name(rtcGetDeviceError(nullptr)) + ")");
    rtcSetDeviceErrorFunction(impl_->device, &Impl::on_error, impl_.get());
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
    for (unsigned id = 0; id < impl_->entries.size(); ++id) {
        if (impl_->entries[id].shape.kind == ObjectKind::HeightNet)
            impl_->add_net(id);
        else
            impl_->add_quadric(id);
    }
    rtcCommitScene(impl_->scene);
    impl_->throw_if_failed();
}

Geometry::~Geometry() = default;

bool Geometry::empty() const {
    return impl_->entries.empty();
}

Hit Geometry::intersect(const Ray& ray) const {
    if (impl_->entries.empty()) return {};
    QueryContext q{};
    rtcInitIntersectContext(&q.rtc);
    q.ray = &ray;
    q.best_t = ray.t_max;
    q.best_entry = -1;
    RTCRayHit rh{};
    rh.ray.org_x = static_cast<float>(ray.origin.x);
    rh.ray.org_y = static_cast<float>(ray.origin.y);
    rh.ray.org_z = static_cast<float>(ray.origin.z);
    rh.ray.dir_x = static_cast<float>(ray.dir.x);
    rh.ray.dir_y = static_cast<float>(ray.dir.y);
    rh.ray.dir_z = static_cast<float>(ray.dir.z);
    // A float window at least as wide as the double one: the callbacks apply the exact one.
    rh.ray.tnear = std::max(0.0f, float_below(ray.t_min));
    rh.ray.tfar = std::isfinite(ray.t_max) ? float_above(ray.t_max) : INFINITY;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &q.rtc, &rh);
    impl_->throw_if_failed();
    if (q.best_entry < 0) return {};

    const Entry& e = impl_->entries[static_cast<std::size_t>(q.best_entry)];
    Hit h;
    h.object = e.object;
    h.t = q.best_t;
    h.world = ray.origin + q.best_t * ray.dir;
    h.object_point =
        e.placed.point_to_object(ray.origin) + q.best_t * e.placed.dir_to_object(ray.dir);
    h.normal_object = q.normal;
    h.normal_world = e.placed.normal_to_world(q.normal);
    h.shading_normal_world = h.normal_world;
    h.face = q.face;
    h.cell = q.cell;
    if (e.shape.kind == ObjectKind::HeightNet) {
        NetHit n;
        n.i = q.net_i, n.j = q.net_j, n.upper = q.net_upper != 0;
        n.b1 = q.net_b1, n.b2 = q.net_b2, n.normal = q.normal;
        h.shading_normal_world = e.placed.normal_to_world(
            geometry_detail::net_shading_normal(e.shape.heights, e.sample_normals, n));
    }
    return h;
}

} // namespace texsim
