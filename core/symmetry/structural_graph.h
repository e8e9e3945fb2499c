#pragma once
// The structural (hierarchical) graph of a robot (report section 4.1): a vertex per module, an
// edge per connection labelled by how the connection is made, and the tree notions built on
// it: a root that minimizes the depth (a tree centre) and the body/effector classification of
// the report's Algorithm 1. See core/symmetry/README.md for the labelling.

#include "core/model/robot_design.h"

#include <QString>
#include <vector>

namespace roombots::symmetry {

/// Number of face classes: the faces of a module up to its 180-degree turn S about z.
constexpr int kFaceClassCount = 5;

/// The face that S (the module's 180-degree turn about its z axis) maps face onto:
/// A-x <-> B+x, A-y <-> B+y, A-z <-> B-z, A+y <-> B-y, A+z <-> B+z.
model::Face turnedFace(model::Face face);

/// Class 0..4 of a face up to S: 0 {A-x, B+x}, 1 {A-y, B+y}, 2 {A-z, B-z}, 3 {A+y, B-y},
/// 4 {A+z, B+z}. A connection made at one face of a class is equivalent to one made at the
/// other face of the class on the turned module.
int faceClass(model::Face face);

/// One connection as an undirected labelled edge between module indices a and b.
struct StructuralEdge {
    int a = 0;                             ///< module index of the parent
    int b = 0;                             ///< module index of the child
    model::Face faceA = model::Face::AmX;  ///< face of a that carries the connection
    model::Face faceB = model::Face::AmX;  ///< face of b that carries the connection
    int rotation = 0;                      ///< 0..3 quarter turns; the same seen from either module
};

/// The structural graph: vertices are module indices of the design (design order).
struct StructuralGraph {
    int moduleCount = 0;
    std::vector<QString> ids;                  ///< module id by index
    std::vector<StructuralEdge> edges;         ///< one per connection, in design order
    std::vector<std::vector<int>> neighbours;  ///< adjacent module indices, ascending

    /// Whether the graph is a path (every module has at most two neighbours).
    bool isPath() const;
};

/// The structural graph of design.
StructuralGraph structuralGraph(const model::RobotDesign& design);

/// Role of a module (report section 4.2.1).
enum class Role {
    Body,      ///< part of the body
    Effector,  ///< part of a leg: no child, or one child that is an effector
};

/// "body" or "effector".
QString roleName(Role role);

/// The graph seen as a tree hanging from a root.
struct RootedTree {
    int root = 0;                            ///< module index of the root
    std::vector<int> parent;                 ///< parent by module index, -1 for the root
    std::vector<int> depth;                  ///< edges from the root
    std::vector<std::vector<int>> children;  ///< children by module index, ascending
    std::vector<Role> role;                  ///< by module index (report Algorithm 1)
    /// Modules in depth-first preorder from the root (children in ascending index order).
    std::vector<int> preorder;
    /// Largest depth: the height of the tree.
    int height() const;
};

/// The root that minimizes the tree's depth: a centre of the tree (the middle of a longest
/// path). When there are two centres (joined by an edge), the one whose side of that edge has
/// more modules wins, then the one with more connections, then the smaller module id: the
/// choice depends on the robot and its ids, never on the order the file lists the modules in.
int electRoot(const StructuralGraph& graph);

/// The tree hanging from root with the body/effector roles of the report's Algorithm 1: a module
/// with no child is an effector; a module with one child is an effector when that child is;
/// every other module is body.
RootedTree rootTree(const StructuralGraph& graph, int root);

/// The roles of design's modules by index, on the elected root (electRoot, rootTree).
std::vector<Role> moduleRoles(const model::RobotDesign& design);

/// The modules on the tree path from module a to module b, both included, in order.
std::vector<int> treePath(const RootedTree& tree, int a, int b);

}  // namespace roombots::symmetry
