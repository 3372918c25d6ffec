// SPDX-License-Identifier: MIT
// A C++ program that includes every public header of the installed core and
// calls into each, so that a header without extern "C" fails to link.
// tests/package/run.sh checks that every installed header is included here.
#include "tire.h"
#include "tire_abi.h"
#include "tire_can.h"
#include "tire_j1939.h"
#include "tire_lssvm.h"
#include "tire_node.h"
#include "tire_q.h"
#include "tire_soil_id.h"

#include <cstdio>

int main()
{
    tire_config_t cfg;
    tire_config_default(&cfg);                       // tire.h
    cfg.link = tire_link_lssvm(&tire_lssvm_default); // tire_lssvm.h
    tire_model_t wheel;
    if (tire_init(&wheel, &cfg) != TIRE_OK) {
        return 1;
    }
    tire_config_q_t qcfg;
    tire_config_default_q(&qcfg); // tire_q.h
    static tire_model_q_t qwheel;
    if (tire_init_q(&qwheel, &qcfg) != TIRE_OK) {
        return 1;
    }
    tire_can_ids_t ids;
    tire_can_ids_default(&ids); // tire_can.h
    const unsigned id = static_cast<unsigned>(tire_can_id(&ids, TIRE_MSG_FORCES, 0U));
    tire_j1939_name_t name;
    tire_j1939_name_default(&name); // tire_j1939.h
    static tire_node_t node;        // tire_node.h
    tire_node_config_t node_cfg;
    tire_node_config_default(&node_cfg);
    if (tire_node_init(&node, &node_cfg) != TIRE_OK) {
        return 1;
    }
    std::printf("cxx consumer: TireForces wheel 0 has identifier 0x%08X, NAME 0x%016llX\n", id,
                static_cast<unsigned long long>(tire_j1939_name_pack(&name)));
    return 0;
}
