#include "core/furniture/demo_room.h"

#include <cmath>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/base/status_macros.h"

namespace samp::furniture {
namespace {

using geometry::Vec2;
using geometry::Vec3;
using scene::ObjectCategory;

// A wall piece: a box of `size` standing on the floor, centred at `centre`.
PlacedObject MakeWall(std::string id, const Vec3& size, const Vec2& centre) {
  PlacedObject wall;
  wall.id = std::move(id);
  wall.category = ObjectCategory::kWall;
  wall.local_mesh = scene::BoxMesh(Vec3(-size.x() / 2, 0, -size.z() / 2),
                                   Vec3(size.x() / 2, size.y(), size.z() / 2));
  wall.pose = geometry::YawTranslation(0, Vec3(centre.x(), 0, centre.y()));
  return wall;
}

// Footprint (x, z extents) of a catalog model turned by `quarter_turns`.
Vec2 TurnedFootprint(const scene::TriangleMesh& mesh, int quarter_turns) {
  const Vec3 size = mesh.Bounds().Size();
  return (quarter_turns % 2 == 0) ? Vec2(size.x(), size.z()) : Vec2(size.z(), size.x());
}

// Turning by +90 degrees about +Y takes a model's front (+Z) to +X.
geometry::Rigid Pose(int quarter_turns, const Vec2& centre) {
  return geometry::YawTranslation(static_cast<float>(quarter_turns * M_PI / 2),
                                  Vec3(centre.x(), 0, centre.y()));
}

class RoomBuilder {
 public:
  explicit RoomBuilder(const Catalog& catalog) : catalog_(catalog) {}

  // Loads `catalog_id`, turns it and places it so that its footprint has a
  // corner at `corner` and extends from there in the signs of `direction`.
  absl::StatusOr<Vec2> PlaceFromCorner(std::string id, ObjectCategory category,
                                       std::string catalog_id, int quarter_turns,
                                       const Vec2& corner, const Vec2& direction) {
    SAMP_ASSIGN_OR_RETURN(scene::TriangleMesh mesh, Load(catalog_id));
    const Vec2 footprint = TurnedFootprint(mesh, quarter_turns);
    const Vec2 centre = corner + 0.5f * direction.cwiseProduct(footprint);
    Add(std::move(id), category, std::move(catalog_id), std::move(mesh),
        Pose(quarter_turns, centre));
    return footprint;
  }

  // Places a chair turned by `quarter_turns` so that its front faces the
  // table centred at `table_centre` with half footprint `table_half`, `gap`
  // from the table's edge.
  absl::Status PlaceChairAtTable(std::string id, std::string catalog_id, int quarter_turns,
                                 const Vec2& table_centre, const Vec2& table_half, float gap) {
    SAMP_ASSIGN_OR_RETURN(scene::TriangleMesh mesh, Load(catalog_id));
    const Vec2 half = 0.5f * TurnedFootprint(mesh, quarter_turns);
    // Where the turned front (+Z) points: quarter turn q maps +Z to
    // (sin(q 90), cos(q 90)); the chair stands on the opposite side.
    const float yaw = static_cast<float>(quarter_turns * M_PI / 2);
    const Vec2 front(std::round(std::sin(yaw)), std::round(std::cos(yaw)));
    const Vec2 centre = table_centre - front.cwiseProduct(table_half + Vec2::Constant(gap) + half);
    Add(std::move(id), ObjectCategory::kChair, std::move(catalog_id), std::move(mesh),
        Pose(quarter_turns, centre));
    return absl::OkStatus();
  }

  void AddGenerated(PlacedObject object) { objects_.push_back(std::move(object)); }

  std::vector<PlacedObject> Release() { return std::move(objects_); }

 private:
  absl::StatusOr<scene::TriangleMesh> Load(const std::string& catalog_id) const {
    const CatalogEntry* entry = catalog_.Find(catalog_id);
    if (entry == nullptr) {
      return absl::NotFoundError(absl::StrCat("the demo room needs catalog entry '", catalog_id,
                                              "', which the library lacks"));
    }
    return catalog_.LoadModel(*entry);
  }

  void Add(std::string id, ObjectCategory category, std::string catalog_id,
           scene::TriangleMesh mesh, const geometry::Rigid& pose) {
    PlacedObject object;
    object.id = std::move(id);
    object.category = category;
    object.catalog_id = std::move(catalog_id);
    object.local_mesh = std::move(mesh);
    object.pose = pose;
    objects_.push_back(std::move(object));
  }

  const Catalog& catalog_;
  std::vector<PlacedObject> objects_;
};

}  // namespace

absl::StatusOr<std::vector<PlacedObject>> BuildDemoRoom(const Catalog& catalog) {
  constexpr float kHalfWidth = kDemoRoomWidth / 2;  // x
  constexpr float kHalfDepth = kDemoRoomDepth / 2;  // z
  constexpr float kT = kDemoWallThickness;
  RoomBuilder room(catalog);

  PlacedObject floor;
  floor.id = "floor";
  floor.category = ObjectCategory::kFloor;
  floor.local_mesh = scene::BoxMesh(Vec3(-kHalfWidth - kT, -kDemoFloorThickness, -kHalfDepth - kT),
                                    Vec3(kHalfWidth + kT, 0, kHalfDepth + kT));
  room.AddGenerated(std::move(floor));
  // North and south walls span the corners; west and east fit between them.
  const Vec3 long_wall(kDemoRoomWidth + 2 * kT, kDemoWallHeight, kT);
  const Vec3 short_wall(kT, kDemoWallHeight, kDemoRoomDepth);
  room.AddGenerated(MakeWall("wall_north", long_wall, Vec2(0, -kHalfDepth - kT / 2)));
  room.AddGenerated(MakeWall("wall_south", long_wall, Vec2(0, kHalfDepth + kT / 2)));
  room.AddGenerated(MakeWall("wall_west", short_wall, Vec2(-kHalfWidth - kT / 2, 0)));
  room.AddGenerated(MakeWall("wall_east", short_wall, Vec2(kHalfWidth + kT / 2, 0)));

  // Plan (x right, z down = south). Living area in the west half: the corner
  // sofa in the north-west corner with its backs to both walls, the sofa on
  // the south wall facing it across 3 m of open floor; bedroom in the
  // north-east; dining table in the south-east. Every group keeps a corridor
  // of 0.9 m or more to its neighbours.
  constexpr float kWallGap = 0.05f;
  const float west = -kHalfWidth + kWallGap, east = kHalfWidth - kWallGap;
  const float north = -kHalfDepth + kWallGap, south = kHalfDepth - kWallGap;
  // The corner sofa ("sofa" in the catalog) has its backs at -z and -x and
  // its chaise along -x, so unturned it fits the north-west corner.
  SAMP_RETURN_IF_ERROR(room.PlaceFromCorner("corner_sofa", ObjectCategory::kLShapedSofa, "sofa", 0,
                                            Vec2(west, north), Vec2(1, 1))
                           .status());
  SAMP_RETURN_IF_ERROR(room.PlaceFromCorner("sofa", ObjectCategory::kSofa, "sofa2", 2,
                                            Vec2(-1.35f, south), Vec2(-1, -1))
                           .status());
  SAMP_RETURN_IF_ERROR(room.PlaceFromCorner("plant", ObjectCategory::kObstacle, "plant", 0,
                                            Vec2(west, south), Vec2(1, -1))
                           .status());
  SAMP_RETURN_IF_ERROR(room.PlaceFromCorner("shelves", ObjectCategory::kObstacle, "verticalShelves",
                                            1, Vec2(west, 0.3f), Vec2(1, 1))
                           .status());
  SAMP_RETURN_IF_ERROR(room.PlaceFromCorner("bookcase", ObjectCategory::kObstacle, "bookcase", 0,
                                            Vec2(-0.46f, north), Vec2(1, 1))
                           .status());
  // Head of the bed (-z in the model) against the east wall.
  SAMP_RETURN_IF_ERROR(
      room.PlaceFromCorner("bed", ObjectCategory::kBed, "bed2", -1, Vec2(east, -2.40f), Vec2(-1, 1))
          .status());
  SAMP_RETURN_IF_ERROR(room.PlaceFromCorner("bedside_table", ObjectCategory::kTable,
                                            "bedsideTable2", -1, Vec2(east, north), Vec2(-1, 1))
                           .status());
  const Vec2 table_corner(1.6f, 1.1f);
  SAMP_ASSIGN_OR_RETURN(const Vec2 table_size,
                        room.PlaceFromCorner("dining_table", ObjectCategory::kTable, "oakTable", 0,
                                             table_corner, Vec2(1, 1)));
  const Vec2 table_half = 0.5f * table_size;
  const Vec2 table_centre = table_corner + table_half;
  // West, east and north of the table; the south side is close to the wall.
  constexpr float kChairGap = 0.02f;
  SAMP_RETURN_IF_ERROR(
      room.PlaceChairAtTable("chair_1", "chair2", 1, table_centre, table_half, kChairGap));
  SAMP_RETURN_IF_ERROR(
      room.PlaceChairAtTable("chair_2", "chair2", -1, table_centre, table_half, kChairGap));
  SAMP_RETURN_IF_ERROR(
      room.PlaceChairAtTable("chair_3", "osakaChair", 0, table_centre, table_half, kChairGap));
  return room.Release();
}

std::vector<scene::ObjectInput> ToObjectInputs(const std::vector<PlacedObject>& objects) {
  std::vector<scene::ObjectInput> inputs;
  inputs.reserve(objects.size());
  for (const PlacedObject& object : objects) {
    scene::ObjectInput input;
    input.id = object.id;
    input.category = object.category;
    input.local_mesh = object.local_mesh;
    input.pose = object.pose;
    inputs.push_back(std::move(input));
  }
  return inputs;
}

absl::StatusOr<std::unique_ptr<const scene::Scene>> BuildDemoScene() {
  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<Catalog> catalog,
                        Catalog::Open(std::string(kDefaultCc0Library)));
  SAMP_ASSIGN_OR_RETURN(std::vector<PlacedObject> room, BuildDemoRoom(*catalog));
  return scene::Scene::Build(ToObjectInputs(room), scene::SceneBuildOptions{});
}

}  // namespace samp::furniture
