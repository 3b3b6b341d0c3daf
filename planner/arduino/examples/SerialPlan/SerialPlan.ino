// SerialPlan: a small robot that takes its plan over the serial line.
//
// Open the Serial Monitor at 115200 baud with "Newline" line endings and
// paste the lines of a plan file (plan.inst, beside this sketch, is one).
// Every line is answered "ok" or with the reason it was refused; the plan
// runs as soon as it is complete and well formed, ten plan cycles a second,
// with the timers (drive intervals, ramping) ticking once a second as on the
// R5 robot. "S C" lists the element counts, "D C <id>" an element's counters.
//
// The robot: a bump switch on pin 2 (closed to ground when it hits
// something), a light sensor on A0, two motors driven by PWM on pins 5
// (left) and 6 (right), and the LED on pin 13.
//
// The Instinct library needs C++14: see the library's README (one line in
// platform.local.txt for the Arduino IDE, two in platformio.ini).
#include <Instinct.h>

// Pins.
const uint8_t BUMPER_PIN = 2;
const uint8_t LIGHT_PIN = A0;
const uint8_t LEFT_MOTOR_PIN = 5;
const uint8_t RIGHT_MOTOR_PIN = 6;
const uint8_t LED_PIN = LED_BUILTIN;

// The IDs the plan uses for the robot's senses and actions (plan.inst).
const uint16_t SENSE_BUMPER = 1;
const uint16_t SENSE_LIGHT = 2;
const uint16_t ACTION_DRIVE = 1;  // value: speed, negative to back up
const uint16_t ACTION_TURN = 2;   // value: speed of the left wheel, the right one stopped
const uint16_t ACTION_STOP = 3;
const uint16_t ACTION_BLINK = 4;

// The plan and its runtime state live here: 8-bit element IDs, room for a
// plan of about 25 elements (the planner says "refused: NoRoom" when a plan's
// R I asks for more than fits).
uint8_t planMemory[384];

char line[96];
uint8_t lineLength = 0;
bool lineTooLong = false;
unsigned long lastCycle = 0;
unsigned long lastTick = 0;

instinct::PlannerConfig<uint8_t> plannerConfig() {
  instinct::PlannerConfig<uint8_t> config;
  config.buffer = planMemory;
  config.bufferSize = sizeof planMemory;
  config.env.readSense = readSense;
  config.env.executeAction = executeAction;
  return config;
}

instinct::Planner<uint8_t> planner(plannerConfig());

void setup() {
  pinMode(BUMPER_PIN, INPUT_PULLUP);
  pinMode(LEFT_MOTOR_PIN, OUTPUT);
  pinMode(RIGHT_MOTOR_PIN, OUTPUT);
  pinMode(LED_PIN, OUTPUT);
  Serial.begin(115200);
  Serial.print(F("Instinct "));
  Serial.print(F(INSTINCT_VERSION_STRING));
  Serial.println(F(": send a plan, one command a line"));
}

void loop() {
  while (Serial.available() > 0) {
    const char c = Serial.read();
    if (c == '\n' || c == '\r') {
      if (lineTooLong)
        Serial.println(F("refused: line too long"));
      else if (lineLength > 0)
        planCommand(line, lineLength);
      lineLength = 0;
      lineTooLong = false;
    } else if (lineLength < sizeof line) {
      line[lineLength++] = c;
    } else {
      lineTooLong = true;
    }
  }

  const unsigned long now = millis();
  if (now - lastCycle >= 100) {
    lastCycle = now;
    planner.runPlan();  // does nothing until a well-formed plan is loaded
  }
  if (now - lastTick >= 1000) {
    lastTick = now;
    planner.processTimers(1);
  }
}

// One plan command: carried out, or refused with the reason and column.
void planCommand(const char* text, uint8_t length) {
  instinct::Output replies;
  replies.line = printReply;
  const instinct::CommandResult r = instinct::runCommand(planner, text, length, &replies);
  if (r.ok()) {
    Serial.println(F("ok"));
    return;
  }
  Serial.print(F("refused: "));
  Serial.print(refusalName(r.refusal));
  Serial.print(F(" at column "));
  Serial.println(r.column);
}

// The replies of the S, D and I commands.
void printReply(void*, const char* text, uint8_t length) {
  Serial.write(text, length);
  Serial.println();
}

const __FlashStringHelper* refusalName(instinct::Refusal r) {
  switch (r) {
    case instinct::Refusal::UnknownCommand: return F("UnknownCommand");
    case instinct::Refusal::MissingField: return F("MissingField");
    case instinct::Refusal::ExtraField: return F("ExtraField");
    case instinct::Refusal::NotANumber: return F("NotANumber");
    case instinct::Refusal::OutOfRange: return F("OutOfRange");
    case instinct::Refusal::DuplicateId: return F("DuplicateId");
    case instinct::Refusal::NoRoom: return F("NoRoom");
    case instinct::Refusal::NotFound: return F("NotFound");
    default: return F("refused");
  }
}

// What the plan's releasers read.
int16_t readSense(void*, uint16_t sense) {
  switch (sense) {
    case SENSE_BUMPER: return digitalRead(BUMPER_PIN) == LOW ? 1 : 0;
    case SENSE_LIGHT: return analogRead(LIGHT_PIN);
    default: return 0;
  }
}

// What the plan's actions do. Each finishes at once here (SUCCESS); a longer
// one would return IN_PROGRESS until it is done.
instinct::Status executeAction(void*, uint16_t action, int16_t value, bool) {
  switch (action) {
    case ACTION_DRIVE:
      setMotors(value, value);
      return instinct::SUCCESS;
    case ACTION_TURN:
      setMotors(value, 0);
      return instinct::SUCCESS;
    case ACTION_STOP:
      setMotors(0, 0);
      return instinct::SUCCESS;
    case ACTION_BLINK:
      digitalWrite(LED_PIN, digitalRead(LED_PIN) == HIGH ? LOW : HIGH);
      return instinct::SUCCESS;
    default:
      return instinct::FAIL;  // an action this robot does not have
  }
}

// Speeds from -255 to 255; this driver has no reverse pin, so backing up
// is shown as driving slowly.
void setMotors(int left, int right) {
  analogWrite(LEFT_MOTOR_PIN, constrain(abs(left), 0, 255));
  analogWrite(RIGHT_MOTOR_PIN, constrain(abs(right), 0, 255));
}
