/*
 * replan.h: the replan system's iceoryx2 messages and service settings, for C and C++ peers
 * (a controller in place of robot-sim, a perception node in place of obstacle-feed, ...).
 *
 * Mirrors the Rust crate ipc-types (wire format v2). The test ipc-types/tests/c_header.rs
 * compiles a C program against this file and compares every sizeof/offsetof, constant and
 * type name with the Rust definitions (core::mem::offset_of!): edit both sides together.
 * The field tables with units are the //! docs of ipc-types/src/{header,obstacles,
 * robot_state,goal,path}.rs.
 *
 * Every message is plain data: little-endian, alignment 8, no implicit padding, fixed
 * arrays with a count that receivers clamp. Every message starts with ReplanHeader:
 * seq counts the publisher's messages from 0; stamp_ns is CLOCK_MONOTONIC in ns
 * (clock_gettime(CLOCK_MONOTONIC, &t); t.tv_sec * 1000000000ull + t.tv_nsec), one clock for
 * every process, so a receiver rejects a stamp more than REPLAN_FUTURE_TOLERANCE_NS ahead.
 *
 * Services: topic T of namespace NS is "replan/NS/T" (REPLAN_TOPIC_*), both a
 * publish-subscribe service carrying the message and an event service of the same name.
 * Set the payload type details to (FixedSize, REPLAN_TYPE_NAME_*, sizeof, alignof); the user
 * header is Rust's unit type (name "()", size 0, alignment 1). Open or create both services
 * with the REPLAN_* service settings below (the same or smaller limits). A publisher sends,
 * then notifies REPLAN_EVENT_NEW_SAMPLE; iceoryx2 notifies REPLAN_EVENT_PUBLISHER_DEAD when a
 * dead publisher is cleaned up. A subscriber attaches the event listener to a WaitSet and on
 * every wake drains the listener first, then every sample, keeping the newest.
 */
#ifndef REPLAN_H
#define REPLAN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#define REPLAN_STATIC_ASSERT(e, m) static_assert(e, m)
#define REPLAN_ALIGNOF(t) alignof(t)
#else
#define REPLAN_STATIC_ASSERT(e, m) _Static_assert(e, m)
#define REPLAN_ALIGNOF(t) _Alignof(t)
#endif

/* ---- iceoryx2 type names (payload TypeDetail) ---------------------------------------- */
#define REPLAN_TYPE_NAME_HEADER "replan::Header"
#define REPLAN_TYPE_NAME_OBSTACLE_WIRE "replan::ObstacleWire.v2"
#define REPLAN_TYPE_NAME_OBSTACLE_SNAPSHOT "replan::ObstacleSnapshot.v2"
#define REPLAN_TYPE_NAME_POSE_WIRE "replan::PoseWire"
#define REPLAN_TYPE_NAME_ROBOT_STATE "replan::RobotState.v2"
#define REPLAN_TYPE_NAME_GOAL "replan::Goal"
#define REPLAN_TYPE_NAME_PLANNED_PATH "replan::PlannedPath.v2"

/* ---- services -------------------------------------------------------------------------- */
#define REPLAN_TOPIC_OBSTACLES "obstacles"     /* ReplanObstacleSnapshot, from the feed */
#define REPLAN_TOPIC_ROBOT_STATE "robot_state" /* ReplanRobotState, from the robot */
#define REPLAN_TOPIC_PATH "path"               /* ReplanPlannedPath, from the planner */
#define REPLAN_TOPIC_GOAL "goal"               /* ReplanGoal, from an operator */
#define REPLAN_DEFAULT_NAMESPACE "default"
#define REPLAN_MAX_NAMESPACE_LEN 64 /* 1..64 characters of [A-Za-z0-9_-] */
/* publish-subscribe settings */
#define REPLAN_HISTORY_SIZE 1
#define REPLAN_SUBSCRIBER_BUFFER 2 /* subscriber_max_buffer_size */
#define REPLAN_ENABLE_SAFE_OVERFLOW 1
#define REPLAN_MAX_PUBLISHERS 4  /* also the event service's max_notifiers */
#define REPLAN_MAX_SUBSCRIBERS 8 /* also the event service's max_listeners */
#define REPLAN_MAX_NODES 16      /* both services */
/* event ids */
#define REPLAN_EVENT_NEW_SAMPLE 1
#define REPLAN_EVENT_PUBLISHER_DEAD 2 /* the event service's notifier_dead_event */

/* ---- header ---------------------------------------------------------------------------- */
#define REPLAN_FUTURE_TOLERANCE_NS 1000000ull

typedef struct {
    uint64_t seq;      /*  0 */
    uint64_t stamp_ns; /*  8 CLOCK_MONOTONIC ns */
} ReplanHeader;

/* ---- obstacles ------------------------------------------------------------------------- */
#define REPLAN_MAX_OBSTACLES 64
#define REPLAN_OBSTACLES_DYNAMIC 1u /* flags bit: the obstacles move every period_s */
#define REPLAN_OBSTACLES_KNOWN_FLAGS 1u
#define REPLAN_MAX_SPEED_BOUND_MPS 50.0

typedef struct {
    double x, y, r;   /*  0  m, world frame; r > 0 */
    double vx, vy;    /* 24  m/s velocity estimate, 0 when unknown */
} ReplanObstacleWire;

typedef struct {
    ReplanHeader header;                            /*  0 */
    uint32_t count;                                 /* 16 obstacles in use, <= 64 */
    uint32_t flags;                                 /* 20 REPLAN_OBSTACLES_* bits */
    double period_s;                                /* 24 s between updates, 0 = static */
    double speed_bound_mps;                         /* 32 no obstacle is faster (m/s) */
    ReplanObstacleWire obstacles[REPLAN_MAX_OBSTACLES]; /* 40 */
} ReplanObstacleSnapshot;

/* ---- robot state ----------------------------------------------------------------------- */
#define REPLAN_NO_SEQ UINT64_MAX /* goal_seq / path_seq before any goal or path */
#define REPLAN_ROBOT_REACHED 1u
#define REPLAN_ROBOT_STOPPED_STALE 2u    /* the path or the obstacles are too old */
#define REPLAN_ROBOT_STOPPED_UNSAFE 4u   /* the path is not collision-free */
#define REPLAN_ROBOT_STOPPED_NO_PATH 8u  /* no path to follow */
#define REPLAN_ROBOT_COLLIDING 16u       /* in collision right now */
#define REPLAN_ROBOT_WAITING 32u         /* at the end of a STANDOFF path */
#define REPLAN_ROBOT_SAFETY_SLOW 64u     /* the reactive safety layer slowed the robot */
#define REPLAN_ROBOT_SAFETY_STOP 128u    /* ... or stopped it */
#define REPLAN_ROBOT_EVADING 256u        /* following an EVADE path */
#define REPLAN_ROBOT_KNOWN_STATUS 511u

typedef struct {
    double x, y, theta; /* m, m, rad counter-clockwise from +x */
} ReplanPoseWire;

typedef struct {
    ReplanHeader header;     /*   0 */
    ReplanPoseWire odom;     /*  16 odometry estimate: what the planner plans from */
    ReplanPoseWire truth;    /*  40 ground truth (collisions are judged on it) */
    double v_mps;            /*  64 */
    double omega_radps;      /*  72 */
    double distance_m;       /*  80 driven on the current trip, >= 0 */
    double goal_x, goal_y;   /*  88 the goal pursued */
    uint64_t goal_seq;       /* 104 its ReplanGoal seq (0: the scenario's goal), or NO_SEQ */
    uint64_t path_seq;       /* 112 latest accepted path, or NO_SEQ */
    uint32_t status;         /* 120 REPLAN_ROBOT_* bits */
    uint32_t collisions;     /* 124 collision episodes so far */
    double min_clearance_m;  /* 128 smallest clearance so far (+inf: none) */
} ReplanRobotState;

/* ---- goal ------------------------------------------------------------------------------ */
typedef struct {
    ReplanHeader header; /*  0 seq: one per goal, from 1 */
    double x, y;         /* 16 m */
} ReplanGoal;

/* ---- path ------------------------------------------------------------------------------ */
#define REPLAN_MAX_WAYPOINTS 128
#define REPLAN_PATH_OK 0u       /* follow it */
#define REPLAN_PATH_UNSAFE 1u   /* not collision-free: do not follow */
#define REPLAN_PATH_NO_PATH 2u  /* the goal is unreachable */
#define REPLAN_PATH_STALE 3u    /* no fresh obstacles: do not follow */
#define REPLAN_PATH_STANDOFF 4u /* goal covered: follow, wait at the end */
#define REPLAN_PATH_EVADE 5u    /* an obstacle will reach the robot: follow */
#define REPLAN_PATH_PHASE_FINAL 0u
#define REPLAN_PATH_PHASE_EARLY 1u /* published at once, a final one follows */
#define REPLAN_PATH_REASON_NONE 0u
#define REPLAN_PATH_REASON_GOAL_COVERED 1u
#define REPLAN_PATH_REASON_GOAL_WALLED_IN 2u
#define REPLAN_PATH_REASON_START_COVERED 3u
#define REPLAN_PATH_REASON_NOT_FOUND 4u
#define REPLAN_PATH_REASON_STALE 5u
#define REPLAN_PATH_REASON_THREATENED 6u
#define REPLAN_PATH_REASON_HELD 7u /* status OK: out of time, the current path kept */
#define REPLAN_ALGORITHM_NONE 0u
#define REPLAN_ALGORITHM_HHO_AVOA 1u
#define REPLAN_ALGORITHM_HHO 2u
#define REPLAN_ALGORITHM_AVOA 3u
#define REPLAN_ALGORITHM_WOA 4u
#define REPLAN_ALGORITHM_GWO 5u
#define REPLAN_ALGORITHM_SCA 6u
#define REPLAN_ALGORITHM_EXACT 7u

typedef struct {
    ReplanHeader header;         /*   0 stamp = publish time */
    uint64_t obstacles_seq;      /*  16 the snapshot it was planned on */
    uint64_t obstacles_stamp_ns; /*  24 */
    uint64_t state_seq;          /*  32 the robot state it was planned from */
    uint64_t state_stamp_ns;     /*  40 */
    uint64_t goal_seq;           /*  48 the goal planned to (NO_SEQ reads as 0) */
    double cost;                 /*  56 objective (+inf: no feasible path) */
    double length_m;             /*  64 */
    double duration_s;           /*  72 */
    double min_clearance_m;      /*  80 to the inflated obstacles (< 0: penetrates) */
    uint64_t planning_ns;        /*  88 */
    uint64_t budget_ns;          /*  96 */
    uint64_t evals;              /* 104 */
    uint64_t iterations;         /* 112 */
    uint32_t status;             /* 120 REPLAN_PATH_OK ... REPLAN_PATH_EVADE */
    uint32_t algorithm;          /* 124 REPLAN_ALGORITHM_* */
    uint32_t count;              /* 128 waypoints in use, <= 128 */
    uint32_t phase;              /* 132 REPLAN_PATH_PHASE_* */
    uint32_t reason;             /* 136 REPLAN_PATH_REASON_* */
    uint32_t _pad;               /* 140 0 */
    double waypoints[REPLAN_MAX_WAYPOINTS][2]; /* 144 {x, y} m, start first */
} ReplanPlannedPath;

/* Follow a path only if its status is followable, its goal_seq is your goal and its
 * stamp is fresh; at the end of a STANDOFF path wait (REPLAN_ROBOT_WAITING). */
static inline int replan_path_is_followable(uint32_t status) {
    return status == REPLAN_PATH_OK || status == REPLAN_PATH_STANDOFF ||
           status == REPLAN_PATH_EVADE;
}

/* ---- the layout, checked where this header is compiled ------------------------------- */
REPLAN_STATIC_ASSERT(sizeof(ReplanHeader) == 16, "ReplanHeader");
REPLAN_STATIC_ASSERT(sizeof(ReplanObstacleWire) == 40, "ReplanObstacleWire");
REPLAN_STATIC_ASSERT(sizeof(ReplanObstacleSnapshot) == 2600, "ReplanObstacleSnapshot");
REPLAN_STATIC_ASSERT(offsetof(ReplanObstacleSnapshot, count) == 16, "count");
REPLAN_STATIC_ASSERT(offsetof(ReplanObstacleSnapshot, obstacles) == 40, "obstacles");
REPLAN_STATIC_ASSERT(sizeof(ReplanPoseWire) == 24, "ReplanPoseWire");
REPLAN_STATIC_ASSERT(sizeof(ReplanRobotState) == 136, "ReplanRobotState");
REPLAN_STATIC_ASSERT(offsetof(ReplanRobotState, status) == 120, "status");
REPLAN_STATIC_ASSERT(offsetof(ReplanRobotState, min_clearance_m) == 128, "min_clearance_m");
REPLAN_STATIC_ASSERT(sizeof(ReplanGoal) == 32, "ReplanGoal");
REPLAN_STATIC_ASSERT(sizeof(ReplanPlannedPath) == 2192, "ReplanPlannedPath");
REPLAN_STATIC_ASSERT(offsetof(ReplanPlannedPath, status) == 120, "status");
REPLAN_STATIC_ASSERT(offsetof(ReplanPlannedPath, phase) == 132, "phase");
REPLAN_STATIC_ASSERT(offsetof(ReplanPlannedPath, waypoints) == 144, "waypoints");
REPLAN_STATIC_ASSERT(REPLAN_ALIGNOF(ReplanObstacleSnapshot) == 8, "alignment");
REPLAN_STATIC_ASSERT(REPLAN_ALIGNOF(ReplanRobotState) == 8, "alignment");
REPLAN_STATIC_ASSERT(REPLAN_ALIGNOF(ReplanPlannedPath) == 8, "alignment");

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* REPLAN_H */
