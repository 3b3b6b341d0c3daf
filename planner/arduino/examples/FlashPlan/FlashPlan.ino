// FlashPlan: a robot whose plan is burnt into flash with the sketch.
//
// plan_image.h holds the plan (plan.inst, beside this sketch) as a binary
// image in program memory (PROGMEM): only the plan's runtime state takes
// RAM: 94 bytes for this plan with the element counters and monitor flags
// (27 with `#define INSTINCT_COUNTERS 0` and `#define INSTINCT_MONITOR 0`
// before `#include <Instinct.h>`), so it fits an Uno's 2 KB with room to spare.
// To change the plan, edit plan.inst, check it, and write the image again:
//
//   instinct check plan.inst --target atmega328p
//   instinct image plan.inst -o plan_image.h
//
// The robot: an ultrasonic range finder (trigger pin 7, echo pin 8), a bump
// switch on pin 2 (closed to ground when it hits something), two motors by
// PWM on pins 5 (left) and 6 (right), a buzzer on pin 9. Ten plan cycles a
// second; the Serial Monitor (115200 baud) shows what the plan does.
//
// The Instinct library needs C++14: see the library's README.
#include <Instinct.h>

#include "plan_image.h"

const uint8_t BUMPER_PIN = 2;
const uint8_t LEFT_MOTOR_PIN = 5;
const uint8_t RIGHT_MOTOR_PIN = 6;
const uint8_t TRIGGER_PIN = 7;
const uint8_t ECHO_PIN = 8;
const uint8_t BUZZER_PIN = 9;

// The IDs plan.inst gives the robot's senses and actions.
const uint16_t SENSE_RANGE = 1;
const uint16_t SENSE_BUMPER = 2;
const uint16_t ACTION_DRIVE = 1;
const uint16_t ACTION_TURN = 2;
const uint16_t ACTION_STOP = 3;
const uint16_t ACTION_BEEP = 4;

// The image planner reads the plan from flash (PgmMem); 8-bit element IDs,
// as plan_image.h was written with.
instinct::ImagePlanner<uint8_t, instinct::PgmMem> planner((instinct::Env()));
uint8_t runtimeMemory[128];
bool planRunning = false;
unsigned long lastCycle = 0;

void setup() {
  pinMode(BUMPER_PIN, INPUT_PULLUP);
  pinMode(TRIGGER_PIN, OUTPUT);
  pinMode(ECHO_PIN, INPUT);
  pinMode(LEFT_MOTOR_PIN, OUTPUT);
  pinMode(RIGHT_MOTOR_PIN, OUTPUT);
  pinMode(BUZZER_PIN, OUTPUT);
  Serial.begin(115200);

  instinct::Env env;
  env.readSense = readSense;
  env.executeAction = executeAction;
  planner.setEnv(env);
  instinct::ProblemSink problems;
  problems.onProblem = reportProblem;
  // Refused when the image is damaged, was written for another ID width or
  // image format, or needs more runtime memory than runtimeMemory holds.
  planRunning = planImageIdBits == 8 &&
                planner.attach(planImage, sizeof planImage, runtimeMemory, sizeof runtimeMemory, problems);
  Serial.print(F("plan image by "));
  Serial.print(reinterpret_cast<const __FlashStringHelper*>(planImageWriter));
  Serial.print(planRunning ? F(": running, ") : F(": refused, "));
  Serial.print(static_cast<unsigned>(planner.runtimeBytesFor(planImage, sizeof planImage)));
  Serial.println(F(" bytes of RAM"));
}

void loop() {
  if (!planRunning) return;
  const unsigned long now = millis();
  if (now - lastCycle >= 100) {
    lastCycle = now;
    planner.runPlan();
  }
}

void reportProblem(void*, const instinct::Problem& p) {
  Serial.print(F("plan problem "));
  Serial.print(static_cast<int>(p.code));
  Serial.print(F(" at element "));
  Serial.println(p.id);
}

// The range ahead in cm (an HC-SR04: the echo pulse lasts 58 us per cm);
// 400 when nothing answers.
int16_t rangeCm() {
  digitalWrite(TRIGGER_PIN, HIGH);
  delayMicroseconds(10);
  digitalWrite(TRIGGER_PIN, LOW);
  const unsigned long start = micros();
  while (digitalRead(ECHO_PIN) == LOW)
    if (micros() - start > 5000) return 400;
  const unsigned long rise = micros();
  while (digitalRead(ECHO_PIN) == HIGH)
    if (micros() - rise > 23200) return 400;
  return static_cast<int16_t>((micros() - rise) / 58);
}

int16_t readSense(void*, uint16_t sense) {
  switch (sense) {
    case SENSE_RANGE: return rangeCm();
    case SENSE_BUMPER: return digitalRead(BUMPER_PIN) == LOW ? 1 : 0;
    default: return 0;
  }
}

instinct::Status executeAction(void*, uint16_t action, int16_t value, bool) {
  switch (action) {
    case ACTION_DRIVE:
      setMotors(value, value);
      break;
    case ACTION_TURN:
      setMotors(value, -value);
      break;
    case ACTION_STOP:
      setMotors(0, 0);
      break;
    case ACTION_BEEP:
      for (int16_t i = 0; i < value; ++i) {
        digitalWrite(BUZZER_PIN, HIGH);
        delay(50);
        digitalWrite(BUZZER_PIN, LOW);
        delay(50);
      }
      break;
    default:
      return instinct::FAIL;
  }
  Serial.print(F("action "));
  Serial.print(action);
  Serial.print(' ');
  Serial.println(value);
  return instinct::SUCCESS;
}

// Speeds from -255 to 255 (this driver has no reverse pin: the magnitude only).
void setMotors(int left, int right) {
  analogWrite(LEFT_MOTOR_PIN, constrain(abs(left), 0, 255));
  analogWrite(RIGHT_MOTOR_PIN, constrain(abs(right), 0, 255));
}
