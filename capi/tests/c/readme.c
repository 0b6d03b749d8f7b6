#include <jam.h>
#include <stdio.h>

int main(void) {
    JamPredictor *predictor = NULL;
    JamResult *result = NULL;
    JamMode best;
    int ok = jam_predictor_load("weights/jam_paper_f16.safetensors", &predictor) == JAM_OK &&
             jam_predict_scene_file(predictor, "examples/intersection.json", &result) == JAM_OK &&
             jam_result_mode(result, 0, &best) == JAM_OK;           /* most probable first */
    if (ok) {
        printf("p = %.3f, agent 0 after 8 s at (%.1f, %.1f)\n", best.probability,
               best.agents[0][79].x, best.agents[0][79].y);         /* 80 steps of 0.1 s */
    } else {
        fprintf(stderr, "jam: %s\n", jam_last_error());
    }
    jam_result_free(&result);
    jam_predictor_free(&predictor);
    return ok ? 0 : 1;
}
