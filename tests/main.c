#include "harness.h"
#include "suites.h"
#include "tire.h"

#include <stdio.h>

int main(void)
{
    printf("core tests, %s build\n", TIRE_REAL_DOUBLE ? "double" : "float");
    suite_math();
    suite_terrain();
    suite_model();
    suite_lssvm();
    suite_can();
    suite_node();
    return th_finish();
}
