// pks_model.cpp - scene assembly and model indexing.  The scene is the robot MJCF with the
// ground plane and (optionally) a static platform box spliced into its <worldbody>; it is
// compiled from an in-memory virtual file (no temp files, nothing written to disk).
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include "pks_internal.h"

namespace pks {

static const char *kLegs[PK_NUM_LEGS] = {"FR", "FL", "RR", "RL"};
static const char *kJoints[3] = {"hip", "thigh", "calf"};

double support_height(const pks_config_t &cfg) {
    return cfg.scene == PKS_SCENE_START_PLATFORM ? cfg.platform_h : 0.0;
}

// A static box of full size sx x sy, top at height h, centred at (x, y), yawed.
static void box_xml(std::ostringstream &o, const char *name, double x, double y, double yaw, double sx,
                    double sy, double h, double mu) {
    o << "<geom name=\"" << name << "\" type=\"box\" pos=\"" << x << ' ' << y << ' ' << 0.5 * h
      << "\" euler=\"0 0 " << yaw << "\" size=\"" << 0.5 * sx << ' ' << 0.5 * sy << ' ' << 0.5 * h
      << "\" friction=\"" << mu << " 0.005 0.0001\" rgba=\"0.55 0.45 0.35 1\"/>\n";
}

static std::string world_geoms(const pks_config_t &cfg) {
    std::ostringstream o;
    o.precision(17);
    o << "\n<geom name=\"ground\" type=\"plane\" size=\"0 0 1\" friction=\"" << cfg.perturb.friction
      << " 0.005 0.0001\" rgba=\"0.8 0.8 0.8 1\"/>\n";
    if (cfg.platform_h > 0.0) {
        // Start platform: the robot starts on top of it; like the landing platform it is placed
        // by platform_xy / platform_yaw (default: centred below the robot's start at the origin),
        // so a down-jump box can end at a step edge between the start and landing footprints.
        if (cfg.scene == PKS_SCENE_START_PLATFORM || cfg.scene == PKS_SCENE_LAND_PLATFORM)
            box_xml(o, "platform", cfg.platform_xy[0], cfg.platform_xy[1], cfg.platform_yaw,
                    cfg.platform_size[0], cfg.platform_size[1], cfg.platform_h, cfg.perturb.friction);
    }
    return o.str();
}

mjModel *load_scene(const pks_config_t &cfg, std::string &err) {
    std::string path = std::string(cfg.model_dir) + "/" + cfg.robot + ".xml";
    std::ifstream f(path);
    if (!f) {
        err = "cannot open robot model " + path;
        return nullptr;
    }
    std::stringstream ss;
    ss << f.rdbuf();
    std::string xml = ss.str();
    const std::string tag = "<worldbody>";
    size_t at = xml.find(tag);
    if (at == std::string::npos) {
        err = path + ": no <worldbody>";
        return nullptr;
    }
    xml.insert(at + tag.size(), world_geoms(cfg));

    std::unique_ptr<mjVFS> vfs(new mjVFS);
    mj_defaultVFS(vfs.get());
    const char *vname = "pronk_scene.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), vname, (int)xml.size()) != 0) {
        err = "VFS failure";
        return nullptr;
    }
    int id = mj_findFileVFS(vfs.get(), vname);
    std::memcpy(vfs->filedata[id], xml.data(), xml.size());
    char e[1000] = "";
    mjModel *m = mj_loadXML(vname, vfs.get(), e, sizeof e);
    mj_deleteVFS(vfs.get());
    if (!m) {
        err = path + ": " + e;
        return nullptr;
    }
    return m;
}

static int sensor_adr(const mjModel *m, const char *name, std::string &err) {
    int id = mj_name2id(m, mjOBJ_SENSOR, name);
    if (id < 0) {
        err += std::string(" missing sensor ") + name;
        return -1;
    }
    return m->sensor_adr[id];
}

bool resolve_index(const mjModel *m, Index &ix, std::string &err) {
    char name[64];
    for (int leg = 0; leg < PK_NUM_LEGS; ++leg) {
        for (int j = 0; j < 3; ++j) {
            std::snprintf(name, sizeof name, "%s_%s_joint", kLegs[leg], kJoints[j]);
            int jid = mj_name2id(m, mjOBJ_JOINT, name);
            if (jid < 0) {
                err = std::string("model has no joint ") + name;
                return false;
            }
            ix.qadr[3 * leg + j] = m->jnt_qposadr[jid];
            ix.vadr[3 * leg + j] = m->jnt_dofadr[jid];
        }
        std::snprintf(name, sizeof name, "%s_foot", kLegs[leg]);
        ix.foot_geom[leg] = mj_name2id(m, mjOBJ_GEOM, name);
        if (ix.foot_geom[leg] < 0) {
            err = std::string("model has no geom ") + name;
            return false;
        }
    }
    int root = mj_name2id(m, mjOBJ_JOINT, "root");
    ix.trunk_body = mj_name2id(m, mjOBJ_BODY, "trunk");
    if (root < 0 || m->jnt_type[root] != mjJNT_FREE || ix.trunk_body < 0) {
        err = "model needs body 'trunk' with free joint 'root'";
        return false;
    }
    ix.root_q = m->jnt_qposadr[root];
    ix.root_v = m->jnt_dofadr[root];
    err.clear();
    ix.acc_adr = sensor_adr(m, "imu_acc", err);
    ix.com_adr = sensor_adr(m, "com_pos", err);
    ix.comvel_adr = sensor_adr(m, "com_vel", err);
    if (!err.empty()) {
        err = "model:" + err;
        return false;
    }
    return true;
}

void geom_roles(const mjModel *m, const Index &ix, int *role) {
    for (int g = 0; g < m->ngeom; ++g) role[g] = m->geom_bodyid[g] == 0 ? ROLE_WORLD : ROLE_NONFOOT;
    for (int leg = 0; leg < PK_NUM_LEGS; ++leg) role[ix.foot_geom[leg]] = leg;
}

}  // namespace pks
