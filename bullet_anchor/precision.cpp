// Bullet precision guard: the same scalar type in our headers and the float64 library.
#include "precision.h"

#include <btBulletDynamicsCommon.h>

#include <memory>

namespace selfright::bullet_anchor {

static_assert(sizeof(btScalar) == 8,
              "Bullet must be used in double precision (BT_USE_DOUBLE_PRECISION)");

std::size_t BulletScalarBytes() { return sizeof(btScalar); }

int BulletVersion() { return btGetVersion(); }

double BulletFreeFallDrop(double dt, int steps, double gravity) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -gravity));
  btSphereShape shape(0.01);
  btVector3 inertia(0, 0, 0);
  shape.calculateLocalInertia(1.0, inertia);
  btDefaultMotionState motion(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 10)));
  btRigidBody body(btRigidBody::btRigidBodyConstructionInfo(1.0, &motion, &shape, inertia));
  body.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&body);
  for (int i = 0; i < steps; ++i) world.stepSimulation(dt, 0, dt);
  const double drop = body.getCenterOfMassPosition().z() - 10.0;
  world.removeRigidBody(&body);
  return drop;
}

}  // namespace selfright::bullet_anchor
